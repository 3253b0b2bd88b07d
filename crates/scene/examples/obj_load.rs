//! Measures OBJ loading at scale: writes a UV sphere of about N triangles as an OBJ (with
//! normals and texture coordinates, as exporters write them), loads it with
//! `obj::load_obj_objects`, and prints the file size, load time, MB/s, triangles/s and the
//! process's peak resident memory (Linux `VmHWM`).
//!
//! `cargo run --release -p illume-scene --example obj_load -- 100000 1000000`

use illume_scene::builtin::{self, Detail};
use std::io::Write;
use std::time::Instant;

fn peak_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}

fn main() {
    let counts: Vec<u64> = std::env::args().skip(1).filter_map(|a| a.parse().ok()).collect();
    let counts = if counts.is_empty() { vec![100_000, 1_000_000] } else { counts };
    for n in counts {
        let mesh = builtin::by_name("sphere", Detail::Triangles(n)).expect("built in");
        let path = std::env::temp_dir().join(format!("illume-obj-load-{}-{n}.obj", std::process::id()));
        {
            let mut f = std::io::BufWriter::new(std::fs::File::create(&path).expect("temp file"));
            let normals = mesh.normals.as_ref().expect("the sphere has normals");
            let uvs = mesh.uvs.as_ref().expect("the sphere has texture coordinates");
            for p in &mesh.positions {
                writeln!(f, "v {} {} {}", p.x, p.y, p.z).unwrap();
            }
            for t in uvs {
                writeln!(f, "vt {} {}", t.x, t.y).unwrap();
            }
            for n in normals {
                writeln!(f, "vn {} {} {}", n.x, n.y, n.z).unwrap();
            }
            for [a, b, c] in &mesh.indices {
                let (a, b, c) = (a + 1, b + 1, c + 1);
                writeln!(f, "f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}").unwrap();
            }
        }
        let bytes = std::fs::metadata(&path).expect("written").len() as f64;
        let start = Instant::now();
        let imported = illume_scene::obj::load_obj_objects(&path).expect("loads");
        let secs = start.elapsed().as_secs_f64();
        let tris: usize = imported.objects.iter().map(|o| o.mesh.triangle_count()).sum();
        println!(
            "{tris} triangles, {:.1} MB: {:.3} s, {:.1} MB/s, {:.2} Mtriangles/s, peak {:.0} MiB",
            bytes / 1e6,
            secs,
            bytes / 1e6 / secs,
            tris as f64 / 1e6 / secs,
            peak_mib().unwrap_or(f64::NAN)
        );
        std::fs::remove_file(&path).ok();
    }
}
