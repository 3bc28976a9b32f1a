//! Gauss-Legendre rules on [-1, 1].

/// 3-point Gauss-Legendre rule: points `0, +-sqrt(3/5)`, weights `8/9, 5/9`,
/// exact for polynomials of degree 5.
pub fn gauss3() -> [(f64, f64); 3] {
    let a = (0.6_f64).sqrt();
    [(-a, 5.0 / 9.0), (0.0, 8.0 / 9.0), (a, 5.0 / 9.0)]
}
