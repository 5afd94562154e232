//! A constraint that holds where any of several TSR sets holds: a whole TSR chain planned as one
//! leg, without the demonstrated boundary poses between its segments (the ablation rows of
//! Table 1). A pose is projected onto each set and the nearest result kept.

use nalgebra::Isometry3;
use serde::{Deserialize, Serialize};

use crate::plan::projector::Projector;
use crate::plan::tsr_set::TsrSet;

/// Poses inside at least one of the sets.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TsrUnion {
    /// The alternatives, each an intersection of TSRs.
    pub sets: Vec<TsrSet>,
}

/// Distance between two poses for choosing the nearest projection: translation (m) plus the
/// rotation angle (rad), the planning metric's 1:1 weighting.
fn pose_distance(a: &Isometry3<f64>, b: &Isometry3<f64>) -> f64 {
    (a.translation.vector - b.translation.vector).norm() + a.rotation.angle_to(&b.rotation)
}

impl Projector<Isometry3<f64>> for TsrUnion {
    fn project(&self, s: &Isometry3<f64>) -> Option<Isometry3<f64>> {
        self.sets.iter().filter_map(|set| set.closest(s)).min_by(|a, b| pose_distance(a, s).total_cmp(&pose_distance(b, s)))
    }

    fn violation(&self, s: &Isometry3<f64>) -> f64 {
        self.sets.iter().map(|set| set.max_distance(s)).fold(f64::INFINITY, f64::min)
    }

    /// A union with an empty set (a free-space segment's unbounded guiding TSR) holds
    /// everywhere; a union of no sets holds nowhere (its violation is infinite).
    fn is_unconstrained(&self) -> bool {
        self.sets.iter().any(|s| s.is_unconstrained())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tsr::bounds::Bounds;
    use crate::tsr::region::Tsr;

    fn slab(x: [f64; 2]) -> TsrSet {
        let mut a = Bounds::unbounded().axes;
        a[0] = x;
        a[1] = [-0.001, 0.001];
        a[2] = [-0.001, 0.001];
        TsrSet::new(vec![Tsr::new(Isometry3::identity(), Isometry3::identity(), Bounds::new(a).unwrap())])
    }

    #[test]
    fn projects_onto_the_nearest_member_and_measures_the_least_violation() {
        let u = TsrUnion { sets: vec![slab([-0.1, 0.0]), slab([0.05, 0.1])] };
        let p = Isometry3::translation(0.07, 0.01, 0.0);
        let q = u.project(&p).unwrap();
        assert!((q.translation.vector - nalgebra::Vector3::new(0.07, 0.001, 0.0)).norm() < 1e-9, "{q:?}");
        assert!(u.violation(&q) <= 1e-9);
        // Between the two slabs: the nearer one's end.
        let gap = Isometry3::translation(0.03, 0.0, 0.0);
        assert!((u.violation(&gap) - 0.02).abs() < 1e-9, "{}", u.violation(&gap));
        assert!((u.project(&gap).unwrap().translation.x - 0.05).abs() < 1e-9);
        assert!(!u.is_unconstrained());
        assert!(TsrUnion { sets: vec![slab([0.0, 0.1]), TsrSet::new(vec![])] }.is_unconstrained());
        let none = TsrUnion { sets: vec![] };
        assert!(!none.is_unconstrained() && none.violation(&p).is_infinite() && none.project(&p).is_none());
    }
}
