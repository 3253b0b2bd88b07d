//! `illume diff` end to end: exact self-comparison, a known PSNR, thresholds and exit codes.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn illume(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_illume")).args(args).current_dir(dir).output().expect("runs")
}

fn tempdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("illume-diff-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap();
    d
}

/// A 32×32 8-bit card; `bump` is added to the red channel of every other pixel.
fn write_card(path: &Path, bump: u8) {
    let img = image::RgbImage::from_fn(32, 32, |x, y| {
        let r = (x * 6) as u8 + if (x + y * 32) % 2 == 0 { bump } else { 0 };
        image::Rgb([r, if (x / 4 + y / 4) % 2 == 0 { 40 } else { 200 }, (y * 7) as u8])
    });
    img.save(path).unwrap();
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn an_image_against_itself_is_identical_and_passes() {
    let d = tempdir("self");
    write_card(&d.join("a.png"), 0);
    let o =
        illume(&["diff", "a.png", "a.png", "--max-error", "0", "--min-psnr", "1000", "--min-ssim", "1"], &d);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let text = stdout(&o);
    assert!(text.contains("PSNR        inf"), "{text}");
    assert!(text.contains("max error   0.000000"), "{text}");
    assert!(text.contains("differing   0 pixels"), "{text}");
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_known_perturbation_reports_the_known_psnr_and_fails_thresholds() {
    let d = tempdir("known");
    write_card(&d.join("a.png"), 0);
    write_card(&d.join("b.png"), 10);
    // Red +10 levels on half the pixels: PSNR = 10·log10(6·25.5²) = 35.912 dB.
    let o = illume(&["diff", "a.png", "b.png", "--out", "heat.png"], &d);
    assert_eq!(o.status.code(), Some(0));
    let text = stdout(&o);
    assert!(text.contains("PSNR        35.912 dB"), "{text}");
    assert!(text.contains("(10.0/255)"), "{text}");
    assert!(text.contains("differing   512 pixels (50.00 %)"), "{text}");
    let heat = image::open(d.join("heat.png")).unwrap().into_rgb8();
    assert_eq!(heat.get_pixel(0, 0).0, [255, 255, 255], "largest error is white");
    assert_eq!(heat.get_pixel(1, 0).0, [0, 0, 0], "no error is black");

    let code = |extra: &[&str]| {
        let mut args = vec!["diff", "-q", "a.png", "b.png"];
        args.extend_from_slice(extra);
        illume(&args, &d).status.code()
    };
    assert_eq!(code(&["--min-psnr", "35.9"]), Some(0));
    assert_eq!(code(&["--min-psnr", "36"]), Some(1));
    assert_eq!(code(&["--max-error", "0.04"]), Some(0));
    assert_eq!(code(&["--max-error", "0.039"]), Some(1));
    assert_eq!(code(&["--min-ssim", "1"]), Some(1));
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn bad_input_is_exit_code_2() {
    let d = tempdir("bad");
    write_card(&d.join("a.png"), 0);
    image::RgbImage::new(8, 8).save(d.join("small.png")).unwrap();
    fs::write(d.join("junk.png"), b"not a png").unwrap();
    for (args, needle) in [
        (vec!["diff", "a.png", "missing.png"], "missing.png"),
        (vec!["diff", "a.png", "junk.png"], "junk.png"),
        (vec!["diff", "a.png", "small.png"], "small.png: is 8×8 but a.png is 32×32"),
        (vec!["diff", "a.png", "a.png", "--max-error", "-1"], "--max-error"),
        (vec!["diff", "a.png", "a.png", "--out", "heat.jpg"], "--out"),
    ] {
        let o = illume(&args, &d);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    fs::remove_dir_all(&d).unwrap();
}
