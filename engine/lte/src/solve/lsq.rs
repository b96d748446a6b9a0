//! Choice of the least-squares kernel for a weighted system: banded Givens QR when the rows
//! are banded (every LTE operator and most constraint sets), faer sparse QR otherwise.

use super::{BandedQr, SparseQr};
use crate::error::Result;
use crate::rows::RowSystem;

/// Which QR kernel factorizes a weighted system.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum QrBackend {
    /// Banded Givens QR when the bandwidth is at most [`BAND_LIMIT`], sparse QR otherwise.
    #[default]
    Auto,
    /// Always the banded Givens QR (memory `n * (bandwidth + 1)`).
    Banded,
    /// Always faer's sparse QR (supernodal).
    Sparse,
}

/// Largest bandwidth for which `Auto` picks the banded kernel.
pub const BAND_LIMIT: usize = 64;

/// Upper bandwidth of a row system: the widest row support minus one.
pub(crate) fn bandwidth(sys: &RowSystem) -> usize {
    sys.bandwidth()
}

/// A factorized weighted system. The banded variant is the common one, so it is stored inline.
#[derive(Debug)]
#[allow(clippy::large_enum_variant)]
pub(crate) enum LsqFactor {
    Banded(BandedQr),
    Sparse(Box<SparseQr>),
}

impl LsqFactor {
    pub(crate) fn factor(sys: &RowSystem, backend: QrBackend, point_of: &dyn Fn(usize) -> usize) -> Result<Self> {
        let banded = match backend {
            QrBackend::Auto => bandwidth(sys) <= BAND_LIMIT,
            QrBackend::Banded => true,
            QrBackend::Sparse => false,
        };
        Ok(if banded { Self::Banded(BandedQr::factor(sys, point_of)?) } else { Self::Sparse(Box::new(SparseQr::factor(sys, point_of)?)) })
    }

    /// Refactorizes in place when the kernel stays the banded one (storage reused), otherwise
    /// builds a new factorization.
    pub(crate) fn refactor(&mut self, sys: &RowSystem, backend: QrBackend, point_of: &dyn Fn(usize) -> usize) -> Result<()> {
        let bw = bandwidth(sys);
        let banded = match backend {
            QrBackend::Auto => bw <= BAND_LIMIT,
            QrBackend::Banded => true,
            QrBackend::Sparse => false,
        };
        match self {
            Self::Banded(qr) if banded => qr.refactor_with_bandwidth(sys, bw, point_of),
            _ => {
                *self = Self::factor(sys, backend, point_of)?;
                Ok(())
            }
        }
    }

    pub(crate) fn solve(&mut self, rhs: &[f64], x: &mut [f64]) -> Result<()> {
        match self {
            Self::Banded(qr) => {
                qr.solve(rhs, x);
                Ok(())
            }
            Self::Sparse(qr) => qr.solve(rhs, x),
        }
    }

    /// The kernel in use.
    pub(crate) fn backend(&self) -> QrBackend {
        match self {
            Self::Banded(_) => QrBackend::Banded,
            Self::Sparse(_) => QrBackend::Sparse,
        }
    }
}
