//! `slhap render`: ray-trace a scene into a PNG.

use crate::UsageError;
use clap::Args;
use nalgebra::Point3;
use slhap_sim::World;
use slhap_sim::render::{Camera, render};
use std::path::PathBuf;

/// Arguments of `slhap render`.
#[derive(Args)]
pub struct RenderArgs {
    /// Scene file or `builtin:<name>` (default: the built-in tire mockup).
    #[arg(long)]
    scene: Option<String>,
    /// Output PNG file.
    #[arg(long)]
    out: PathBuf,
    /// Camera as `ex,ey,ez,tx,ty,tz[,fov_deg]`: eye and target in metres,
    /// vertical field of view in degrees (default: a view of the mockup
    /// from the front left).
    #[arg(long)]
    camera: Option<String>,
    /// Image width in pixels (1 to 8192).
    #[arg(long, default_value_t = 960, value_parser = clap::value_parser!(u32).range(1..=8192))]
    width: u32,
    /// Image height in pixels (1 to 8192).
    #[arg(long, default_value_t = 720, value_parser = clap::value_parser!(u32).range(1..=8192))]
    height: u32,
    /// Seconds of physics to run before rendering (let things settle).
    #[arg(long, default_value_t = 0.0)]
    settle: f64,
}

fn parse_camera(s: &str, width: u32, height: u32) -> Result<Camera, UsageError> {
    let v: Result<Vec<f64>, _> = s.split(',').map(|x| x.trim().parse::<f64>()).collect();
    let v = v.map_err(|e| UsageError(format!("--camera `{s}`: {e}; expected ex,ey,ez,tx,ty,tz[,fov_deg]")))?;
    if v.len() != 6 && v.len() != 7 {
        return Err(UsageError(format!("--camera `{s}`: expected 6 or 7 numbers (ex,ey,ez,tx,ty,tz[,fov_deg]), got {}", v.len())));
    }
    let fov = v.get(6).copied().unwrap_or(42.0).to_radians();
    Ok(Camera { eye: Point3::new(v[0], v[1], v[2]), target: Point3::new(v[3], v[4], v[5]), fov, width, height })
}

/// Runs `slhap render`.
pub fn run(a: RenderArgs) -> anyhow::Result<()> {
    let scene = crate::scene_arg::load_scene(a.scene.as_deref())?;
    let camera = match &a.camera {
        Some(s) => parse_camera(s, a.width, a.height)?,
        None => Camera { width: a.width, height: a.height, ..Camera::default() },
    };
    camera.validate().map_err(|e| UsageError(format!("camera: {e}")))?;
    if !(a.settle >= 0.0 && a.settle <= 600.0) {
        return Err(UsageError(format!("--settle {}: expected 0 to 600 seconds", a.settle)).into());
    }
    let mut world = World::new(&scene)?;
    world.step_for(a.settle);
    let t = std::time::Instant::now();
    let frame = render(&world, &camera);
    let ms = t.elapsed().as_secs_f64() * 1e3;
    let png = frame.image.encode_png()?;
    crate::output::write_file("--out", &a.out, png)?;
    println!("wrote {} ({}x{}, rendered in {ms:.0} ms)", a.out.display(), camera.width, camera.height);
    Ok(())
}
