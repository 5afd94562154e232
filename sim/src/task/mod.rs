//! Tasks: the primitive vocabulary, plans and their preconditions.

mod placement;
mod plan;
mod primitive;
mod state;

pub use plan::{DEFAULT_PLANS, Placement, Plan, PlanError};
pub use primitive::{Primitive, PrimitiveCall};
pub use state::{Place, PreconditionError, SymbolicState};
mod narration;
pub use narration::{ArgumentRole, NarrationError, parse_narration, phrasings, render_narration};
