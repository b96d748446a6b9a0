//! Reading fixed-size array parameters with typed errors naming the key.

use mimic_cosim::{ParamError, Params};

pub(crate) fn invalid(key: &str, value: impl ToString, reason: impl ToString) -> ParamError {
    ParamError::Invalid { key: key.into(), value: value.to_string(), reason: reason.to_string() }
}

/// An `N`-element array of finite numbers, default `default`.
pub(crate) fn array<const N: usize>(p: &Params, key: &str, default: [f64; N]) -> Result<[f64; N], ParamError> {
    let v = p.f64_vec_or(key, &default)?;
    let arr: [f64; N] =
        v.as_slice().try_into().map_err(|_| invalid(key, format!("{v:?}"), format!("needs {N} numbers, got {}", v.len())))?;
    if let Some(x) = arr.iter().find(|x| !x.is_finite()) {
        return Err(invalid(key, x, "not finite"));
    }
    Ok(arr)
}

/// A number in `[lo, hi]`.
pub(crate) fn in_range(p: &Params, key: &str, default: f64, lo: f64, hi: f64) -> Result<f64, ParamError> {
    let x = p.f64_or(key, default)?;
    if (lo..=hi).contains(&x) { Ok(x) } else { Err(invalid(key, x, format!("must be in [{lo}, {hi}]"))) }
}

/// An ordered pair `[lo, hi]` with `lo < hi`.
pub(crate) fn interval(p: &Params, key: &str, default: [f64; 2]) -> Result<[f64; 2], ParamError> {
    let v = array::<2>(p, key, default)?;
    if v[0] < v[1] { Ok(v) } else { Err(invalid(key, format!("{v:?}"), "needs [lo, hi] with lo < hi")) }
}
