//! What a user builds: vectors ([`vec3`]), colours ([`rgb`]), the camera
//! ([`camera`], with the per-frame basis its rays come from), spheres, the
//! table, their materials, the light and sky, the validated [`scene`] with its errors
//! ([`error`]), the gallery ([`scenes`]) and the orbiting camera
//! ([`orbit`]). (Named `model`, not `scene`: `fixray::scene` is the public
//! module of [`Scene`](scene::Scene) and its range analysis.)
//!
//! May import: arith.

pub(crate) mod camera;
pub(crate) mod error;
pub(crate) mod light;
pub(crate) mod material;
#[cfg(feature = "orbit")]
pub mod orbit;
pub(crate) mod rgb;
pub mod scene;
pub mod scenes;
pub(crate) mod sphere;
pub(crate) mod table;
pub(crate) mod vec3;
