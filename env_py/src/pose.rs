//! Poses across the Python boundary: `[x, y, z, qx, qy, qz, qw]` (m; a unit quaternion,
//! normalised on the way in).

use crate::error::EnvError;
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};

/// A pose from 7 numbers, or an error naming `what`.
pub(crate) fn pose_of(what: &str, v: &[f64]) -> Result<Isometry3<f64>, EnvError> {
    if v.len() != 7 || v.iter().any(|x| !x.is_finite()) {
        return Err(EnvError::arg(what, format!("expected 7 finite numbers [x, y, z, qx, qy, qz, qw], got {v:?}")));
    }
    let q = Quaternion::new(v[6], v[3], v[4], v[5]);
    if q.norm() < 1e-9 {
        return Err(EnvError::arg(what, "the quaternion is zero"));
    }
    Ok(Isometry3::from_parts(Translation3::new(v[0], v[1], v[2]), UnitQuaternion::from_quaternion(q)))
}

/// A path from lists of 7 numbers, or an error naming the first bad pose (`what[i]`).
pub(crate) fn path_of(what: &str, path: &[Vec<f64>]) -> Result<Vec<Isometry3<f64>>, EnvError> {
    path.iter().enumerate().map(|(i, p)| pose_of(&format!("{what}[{i}]"), p)).collect()
}

/// The 7 numbers of a pose.
pub(crate) fn numbers(p: &Isometry3<f64>) -> [f64; 7] {
    let (t, q) = (p.translation.vector, p.rotation.quaternion());
    [t.x, t.y, t.z, q.i, q.j, q.k, q.w]
}
