//! A CPU renderer for people to look at a scene and for
//! `render_mode="rgb_array"` in the Gymnasium environments.

mod camera;
mod image;
mod raycast;

pub use camera::Camera;
pub use image::Image;
pub use raycast::{Frame, PixelOwner, render};

/// Radius of the ball that marks the demonstrator's hand (and an env's goal) in renders and in
/// recordings' `/scene` (m).
pub const HAND_RADIUS: f64 = 0.02;
