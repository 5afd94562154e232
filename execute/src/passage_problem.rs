//! A passage primitive's planning problem as the planners of Table 1 see it, for planners
//! outside this project (OMPL through Python, `env_py`): the planning space's bounds, a trial's
//! start and goal ([`crate::planning::query`], the same queries `slhap plan-bench` plans), the
//! project's own state and motion checks, the fine re-check every solution must pass, and the
//! learned TSR chain.

use crate::error::{ExecuteError, Result};
use crate::feasibility::{Perturbation, SceneFeasibility, feasibility};
use crate::planning::{MAX_PATH_PENETRATION, fine_recheck, query};
use crate::skill::{Case, Learned, planning_world};
use crate::table1::trial_seed;
use nalgebra::Isometry3;
use slhap_learning::plan::{ConfigurationSpace as _, Se3Space};
use slhap_learning::tsr::LearnedTsr;
use slhap_learning::tsr::feasibility::Feasibility;
use slhap_sim::task::Primitive;

/// One passage primitive learned from a case, in a scene with a perturbation.
pub struct PassageProblem {
    /// The primitive.
    pub primitive: Primitive,
    /// The scene without the moving object, frozen for collision queries.
    pub feasibility: SceneFeasibility,
    /// The learned chain in the reference object's frame.
    pub learned: LearnedTsr,
    /// The reference object's pose in the scene.
    pub reference: Isometry3<f64>,
}

/// One trial's query of a [`PassageProblem`].
#[derive(Debug, Clone)]
pub struct PassageQuery {
    /// The learned chain mapped into the scene, with the trial's start and goal.
    pub learned: LearnedTsr,
    /// The planning space (position bounds and metric) the planners search.
    pub space: Se3Space,
}

impl PassageProblem {
    /// The problem of `case` with its learned chain `learned`, in the case's scene changed by
    /// `perturb`.
    pub fn new(case: &Case, learned: &Learned, perturb: &Perturbation) -> Result<PassageProblem> {
        let (world, reference, target) = planning_world(case, perturb)?;
        Ok(PassageProblem {
            primitive: case.primitive(),
            feasibility: feasibility(&world, target)?,
            learned: learned.tsr.clone(),
            reference,
        })
    }

    /// The query of trial `t` (0-based), as `slhap plan-bench` plans it.
    pub fn query(&self, t: usize) -> Result<PassageQuery> {
        let (learned, space) = query(&self.feasibility, &self.learned, &self.reference, trial_seed(t))?;
        Ok(PassageQuery { learned, space })
    }

    /// Whether the object at `pose` is free of the scene.
    pub fn is_valid(&self, pose: &Isometry3<f64>) -> bool {
        self.feasibility.pose_free(pose)
    }

    /// Whether the straight motion from `a` to `b` is free (the planners' edge check).
    pub fn motion_valid(&self, a: &Isometry3<f64>, b: &Isometry3<f64>) -> bool {
        self.feasibility.motion_free(a, b)
    }

    /// The deepest penetration (m) of `path` in the fine re-check, every 0.2 mm and 0.5°.
    pub fn recheck_depth(&self, path: &[Isometry3<f64>]) -> f64 {
        fine_recheck(&self.feasibility.scene, path)
    }

    /// Whether `path` from the query's start to its goal passes the fine re-check, as a solved
    /// trial of Table 1 must; an error says why not.
    pub fn accepts(&self, q: &PassageQuery, path: &[Isometry3<f64>]) -> Result<()> {
        let near = |a: &Isometry3<f64>, b: &Isometry3<f64>| q.space.distance(a, b) <= 1e-6;
        match (path.first(), path.last()) {
            (Some(a), Some(b)) if near(a, &q.learned.start) && near(b, &q.learned.goal) => {}
            _ => return Err(ExecuteError::invalid("the path does not run from the query's start to its goal (within 1e-6)")),
        }
        let depth = self.recheck_depth(path);
        if depth > MAX_PATH_PENETRATION {
            return Err(ExecuteError::invalid(format!(
                "the path penetrates the scene by {:.3} mm in the fine re-check; at most {:.1} mm is accepted",
                depth * 1e3,
                MAX_PATH_PENETRATION * 1e3
            )));
        }
        Ok(())
    }
}
