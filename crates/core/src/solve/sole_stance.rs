//! The load-driven stance of a parametric sole, as the pipeline, the synthetic truth and the
//! page's default stance run it.

use crate::error::InputError;
use crate::geometry::{ContactElements, SoleMesh};
use crate::laws::ContactModel;
use crate::solve::element_forces::PerElement;
use crate::solve::load_driven::{simulate_load_driven, LoadDrivenOptions, LoadFrame, TiltPivot};
use crate::solve::pose_driven::StanceResult;

/// [`simulate_load_driven`] on `sole` (its contact `elements`, bound by `model`), the toes
/// turning about the sole's MTP hinge, with the default solver settings and the tilts turning
/// about `tilt_pivot`.
///
/// # Errors
/// As [`simulate_load_driven`].
pub fn simulate_sole_stance(
    model: &ContactModel,
    sole: &SoleMesh,
    elements: &ContactElements,
    loads: &[LoadFrame],
    tilt_pivot: TiltPivot,
    per_element: PerElement,
) -> Result<StanceResult, InputError> {
    let hinge = sole.hinge();
    let options = LoadDrivenOptions {
        tilt_pivot,
        ..LoadDrivenOptions::default()
    };
    simulate_load_driven(model, elements, Some(&hinge), loads, &options, per_element)
}
