//! A seed from its measurements (MODEL §13): building it from a
//! 2000-point outline, tracing a 4000 x 3000 photograph, and its strip
//! loads beside the thesis seed's (the same cost per strip).

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;
use samara::config::{Config, MeasuredConfig};
use samara::model::specimen::Specimen;
use samara::model::trace::{self, ImageScale};
use samara::Seed;
use std::f64::consts::PI;
use std::hint::black_box;

/// A maple-like outline [mm] of `n` points: an elliptic nut cap, a
/// straight leading edge and a rounded trailing edge.
fn outline(n: usize) -> Vec<[f64; 2]> {
    let (l, c) = (45.0, 15.0);
    (0..n)
        .map(|k| {
            let t = 2.0 * PI * k as f64 / n as f64;
            let y = 0.5 * l * (1.0 - t.cos());
            let x = c * t.sin().max(0.0) * (1.0 - 0.5 * (y / l - 0.7).powi(2)) + 0.3 * t.sin();
            [x, y]
        })
        .collect()
}

fn measured(n: usize) -> MeasuredConfig {
    MeasuredConfig {
        outline_mm: outline(n),
        mass_mg: 200.0,
        nut_length_mm: 8.0,
        nut_width_mm: 3.0,
        nut_thickness_mm: 3.0,
        nut_mass_mg: Some(120.0),
        ..Default::default()
    }
}

fn bench_seed(c: &mut Criterion) {
    let mut group = c.benchmark_group("measured_seed");
    let m = measured(2000);
    // Built afresh: two nut sizes in turn, so the footprint each thread
    // remembers never matches.
    let mut other = m.clone();
    other.nut_width_mm *= 1.01;
    let pair = [m.clone(), other];
    let mut turn = 0usize;
    group.bench_function("seed_from_2000_point_outline", |b| {
        b.iter(|| {
            turn += 1;
            let mut cfg = Config::preset("thesis-geometry").unwrap();
            cfg.measured = Some(black_box(pair[turn % 2].clone()));
            Seed::from_config(&cfg).unwrap()
        })
    });
    // The outline's checks at the documented maximum of points: no edge
    // crossing another (an R-tree of the edges) and the largest chord (one
    // sweep up the stations); both were quadratic.
    let big = outline(100_000);
    group.bench_function("outline_checks_100000_points", |b| {
        b.iter(|| {
            let p = samara::plane::validate("bench", black_box(big.clone()), &|i| i.to_string())
                .unwrap();
            samara::plane::largest_chord(&p)
        })
    });
    // Built again with other masses only, as a search over the nut mass
    // does: the footprint is remembered.
    let mut masses = 0usize;
    group.bench_function("seed_from_2000_point_outline_new_masses", |b| {
        b.iter(|| {
            masses += 1;
            let mut cfg = Config::preset("thesis-geometry").unwrap();
            let mut mm = m.clone();
            mm.nut_mass_mg = Some(100.0 + (masses % 40) as f64);
            cfg.measured = Some(black_box(mm));
            Seed::from_config(&cfg).unwrap()
        })
    });
    // A photograph: the outline filled dark on a light background, 4000 x
    // 3000 pixels at 60 px/mm, turned by 30°.
    let (w, h) = (4000u32, 3000u32);
    let (s, co) = (30f64.to_radians().sin(), 30f64.to_radians().cos());
    let pts: Vec<[f64; 2]> = outline(400)
        .iter()
        .map(|q| {
            [
                600.0 + 60.0 * (co * q[1] - s * q[0]),
                600.0 + 60.0 * (s * q[1] + co * q[0]),
            ]
        })
        .collect();
    let mut img = image::GrayImage::from_pixel(w, h, image::Luma([220]));
    for y in 0..h {
        let yc = y as f64 + 0.5;
        let mut xs: Vec<f64> = Vec::new();
        for i in 0..pts.len() {
            let (a, b) = (pts[i], pts[(i + 1) % pts.len()]);
            if (a[1] > yc) != (b[1] > yc) {
                xs.push(a[0] + (yc - a[1]) / (b[1] - a[1]) * (b[0] - a[0]));
            }
        }
        xs.sort_by(f64::total_cmp);
        for span in xs.chunks(2) {
            for x in span[0].max(0.0).round() as u32..(span[1].round() as u32).min(w) {
                img.put_pixel(x, y, image::Luma([40]));
            }
        }
    }
    group.sample_size(10);
    group.bench_function("trace_4000x3000_photograph", |b| {
        b.iter(|| {
            trace::trace_gray(
                "bench",
                black_box(&img),
                ImageScale::MmPerPixel(1.0 / 60.0),
                false,
                false,
            )
            .unwrap()
        })
    });
    // The whole path from the file: decoding, then tracing.
    for (ext, fmt) in [
        ("png", image::ImageFormat::Png),
        ("jpg", image::ImageFormat::Jpeg),
    ] {
        let path = std::env::temp_dir().join(format!("samara-bench-seed.{ext}"));
        img.save_with_format(&path, fmt).unwrap();
        group.bench_function(format!("decode_and_trace_4000x3000_{ext}"), |b| {
            b.iter(|| {
                trace::outline_from_image(
                    black_box(&path),
                    ImageScale::MmPerPixel(1.0 / 60.0),
                    false,
                    false,
                )
                .unwrap()
            })
        });
        let _ = std::fs::remove_file(&path);
    }
    group.finish();

    // Loads per strip: a measured seed against the thesis seed, N = 100.
    let mut group = c.benchmark_group("aero_loads_n100");
    let u = Vector3::new(0.35, -0.785, -2.64);
    let om = Vector3::new(0.05, 1.03, 3.39);
    let mut cfg = Config::preset("thesis-geometry").unwrap();
    cfg.measured = Some(measured(2000));
    let seed = Seed::from_config(&cfg).unwrap();
    let _ = Specimen::new(&measured(2000)).unwrap();
    group.bench_function("measured_seed", |b| {
        b.iter(|| {
            seed.aero
                .loads(black_box(&u), black_box(&om), &Vector3::z())
        })
    });
    group.finish();
}

criterion_group!(benches, bench_seed);
criterion_main!(benches);
