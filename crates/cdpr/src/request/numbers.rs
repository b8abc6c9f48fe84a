//! Numbers in options: comma-separated lists, fixed-length vectors, positive quantities.

use super::{Opt, RequestError};

/// Parses `a,b,c` into finite numbers; the error names `option` and the 1-based position.
pub fn parse_list(s: &str, option: Opt) -> Result<Vec<f64>, RequestError> {
    s.split(',')
        .enumerate()
        .map(|(i, t)| {
            let t = t.trim();
            let v: f64 = t.parse().map_err(|_| {
                RequestError::new(option, format!("value {} `{t}` is not a number", i + 1))
            })?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(RequestError::new(
                    option,
                    format!("value {} `{t}` is not finite", i + 1),
                ))
            }
        })
        .collect()
}

/// Exactly `N` comma-separated finite numbers.
pub fn parse_array<const N: usize>(s: &str, option: Opt) -> Result<[f64; N], RequestError> {
    array::<N>(&parse_list(s, option)?, option)
}

/// Every number finite; the error names `option` and the 1-based position.
pub fn check_finite(v: &[f64], option: Opt) -> Result<(), RequestError> {
    match v.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(i) => Err(RequestError::new(
            option,
            format!("value {} `{}` is not finite", i + 1, v[i]),
        )),
    }
}

/// Exactly `N` finite numbers.
pub fn array<const N: usize>(v: &[f64], option: Opt) -> Result<[f64; N], RequestError> {
    check_finite(v, option)?;
    v.try_into().map_err(|_| {
        RequestError::new(
            option,
            format!("expected {N} comma-separated numbers, got {}", v.len()),
        )
    })
}

/// A finite positive number.
pub fn positive(option: Opt, v: f64) -> Result<f64, RequestError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(RequestError::new(
            option,
            format!("must be a finite positive number, got {v}"),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::super::{opt, Frontend};
    use super::*;

    #[test]
    fn lists_and_arrays() {
        assert_eq!(
            parse_list(" 1, 2.5 ,-3", opt::WRENCH).unwrap(),
            [1.0, 2.5, -3.0]
        );
        let e = parse_list("1,x", opt::WRENCH).unwrap_err();
        assert_eq!(e.to_string(), "--wrench: value 2 `x` is not a number");
        let e = parse_list("1,inf", opt::WRENCH).unwrap_err();
        assert_eq!(
            e.message(Frontend::Python),
            "wrench=: value 2 `inf` is not finite"
        );
        let e = parse_array::<6>("1,2,3", opt::WRENCH).unwrap_err();
        assert_eq!(
            e.to_string(),
            "--wrench: expected 6 comma-separated numbers, got 3"
        );
        assert_eq!(array::<2>(&[1.0, 2.0], opt::GUESS).unwrap(), [1.0, 2.0]);
        let e = check_finite(&[1.0, f64::NAN], opt::LENGTHS).unwrap_err();
        assert_eq!(e.to_string(), "--lengths: value 2 `NaN` is not finite");
        assert_eq!(
            positive(opt::DIAMETER_M, -1.0).unwrap_err().to_string(),
            "--diameter-m: must be a finite positive number, got -1"
        );
    }
}
