//! No cohesion (`none`): the model that compiles to nothing.

use super::{Cohesion, CohesionInput, Property};

/// No cohesion: F = 0, no history.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct NoCohesion;

impl Cohesion for NoCohesion {
    type History = ();
    const NAME: &'static str = "none";
    const LIGGGHTS_KEYWORD: Option<&'static str> = None;

    #[inline(always)]
    fn normal_force(&self, _input: &CohesionInput, _history: &mut (), _update: bool) -> f64 {
        0.0
    }

    fn liggghts_properties(&self) -> Vec<Property> {
        Vec::new()
    }
}
