//! The parameters of `lte_planner`, read at once ([`mimic_cosim::Params::typed`]).

use super::Method;
use mimic_cosim::{FilePath, ParamError};
use mimic_lte::{Operator, OperatorSpec};

/// `method`: how the constraints of (2.4) are met.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MethodName {
    Weighted,
    Eliminated,
}

/// `operator`: the deformation operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OperatorName {
    Laplacian,
    L1,
    L2,
    L3,
}

mimic_cosim::typed_params! {
    /// The parameters of `lte_planner` (see the module documentation).
    #[derive(Debug, Clone)]
    pub struct LteParams {
        /// reference trajectory: CSV, header then rows `t, x1..xm` (t in simulation time), relative to the system file
        pub reference: FilePath,
        /// constraint weight of (2.4), > 0; 0 selects the exact (eliminated) form
        pub omega: f64 = 1e6,
        /// `weighted` (rows weighted by `omega`) or `eliminated` (the exact limit)
        pub method: MethodName = "weighted",
        /// look-ahead samples of the `window` output
        pub window: usize = 10,
        /// a replan while running keeps the commanded position and velocity
        pub continuity: bool = true,
        /// deformation operator: the uniform graph Laplacian or finite differences (2.6)-(2.10) of order 1-3
        pub operator: OperatorName = "laplacian",
    }
}

impl LteParams {
    /// Range checks; the solver method they select.
    pub fn validate(&self) -> Result<Method, ParamError> {
        match (self.method, self.omega) {
            (MethodName::Eliminated, _) | (_, 0.0) => Ok(Method::Eliminated),
            (_, w) if w > 0.0 => Ok(Method::Weighted { omega: w }),
            (_, w) => Err(ParamError::invalid("omega", w, "must be > 0, or 0 for the exact (eliminated) form")),
        }
    }

    /// The operator of `operator`.
    pub fn operator(&self) -> OperatorSpec {
        match self.operator {
            OperatorName::Laplacian => OperatorSpec::laplacian(),
            OperatorName::L1 => OperatorSpec::single(Operator::FiniteDifference { order: 1 }),
            OperatorName::L2 => OperatorSpec::single(Operator::FiniteDifference { order: 2 }),
            OperatorName::L3 => OperatorSpec::single(Operator::FiniteDifference { order: 3 }),
        }
    }
}
