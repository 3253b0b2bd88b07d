//! Builds and runs `examples/showcase.rs`, so the documented example cannot go stale.

#[path = "../examples/showcase.rs"]
mod showcase;

#[test]
fn the_showcase_example_runs_and_writes_a_png() {
    let out = std::env::temp_dir().join(format!("illume-example-{}.png", std::process::id()));
    showcase::render_to(&out);
    let img = image::open(&out).unwrap();
    assert_eq!((img.width(), img.height()), (480, 360));
    std::fs::remove_file(&out).unwrap();
}
