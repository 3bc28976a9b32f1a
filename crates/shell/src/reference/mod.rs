//! Closed-form solutions used for verification (spec section 7).

pub mod thick_sphere;

pub use thick_sphere::ThickSphere;
