//! Writes the generated textures of `scenes/textures/`: `earth.png`, an earth-like map made of
//! sums of sines (oceans, continents, ice caps; no downloaded map), and `grid.png`, a UV test
//! grid (cells coloured by u and v, a dark line every eighth). `cargo run --example textures`.

use image::{Rgb, RgbImage};
use std::f32::consts::PI;

/// Land height at longitude `lon` and latitude `lat` (radians): a few sines, positive on land.
fn height(lon: f32, lat: f32) -> f32 {
    let mut h = 0.0;
    for (k, (a, b, c)) in [
        (1.0, 2.0, 0.3),
        (2.0, 3.0, 1.7),
        (3.0, 5.0, 4.1),
        (5.0, 7.0, 2.2),
    ]
    .iter()
    .enumerate()
    {
        let w = 1.0 / (k as f32 + 1.0);
        h += w * (a * lon + c).sin() * (b * lat + 0.5 * c).cos();
    }
    h - 0.15
}

fn earth(width: u32, height_px: u32) -> RgbImage {
    RgbImage::from_fn(width, height_px, |x, y| {
        let lon = (x as f32 + 0.5) / width as f32 * 2.0 * PI;
        let lat = PI * (0.5 - (y as f32 + 0.5) / height_px as f32);
        if lat.abs() > 1.25 {
            return Rgb([235, 240, 245]);
        }
        let h = height(lon, lat);
        if h < 0.0 {
            let deep = (-h * 2.0).min(1.0);
            Rgb([10, (60.0 - 30.0 * deep) as u8, (150.0 - 60.0 * deep) as u8])
        } else if lat.abs() < 0.35 && h < 0.3 {
            Rgb([190, 160, 90])
        } else {
            Rgb([(40.0 + 80.0 * h) as u8, (120.0 - 20.0 * h) as u8, 40])
        }
    })
}

fn grid(side: u32) -> RgbImage {
    RgbImage::from_fn(side, side, |x, y| {
        let cells = 8;
        let cell = side / cells;
        if x % cell == 0 || y % cell == 0 {
            return Rgb([20, 20, 20]);
        }
        let (i, j) = (x / cell, cells - 1 - y / cell);
        Rgb([
            (40 + 200 * i / (cells - 1)) as u8,
            (40 + 200 * j / (cells - 1)) as u8,
            200,
        ])
    })
}

fn main() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/textures");
    std::fs::create_dir_all(dir).expect("scenes/textures can be made");
    earth(256, 128)
        .save(format!("{dir}/earth.png"))
        .expect("earth.png is written");
    grid(64)
        .save(format!("{dir}/grid.png"))
        .expect("grid.png is written");
}
