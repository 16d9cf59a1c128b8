//! Highlights and mirrors ([`Material`]), traced per pixel: the local
//! colour with its Phong term, and one bounce. Only a frame whose scene
//! has a material that is not plain comes here; every other pixel is
//! shaded as before, bit for bit.
//!
//! The colour is computed per channel in the tracer's format `T`, linear in
//! [0, 1], and rounded once to 255 levels. In `I32F32` each product rounds
//! within one `DELTA` (2⁻³²), `1/|D|` and the power `cᵖ` stay within
//! `p + 4` `DELTA` of their values from the rounded `n`, `L` and `D`: far
//! below the half unit (2⁻⁹) that would move a channel's rounding, except
//! where the exact value lies that close to a threshold.

use super::{ExactRenderer, Hit};
use crate::arith::real::Real;
use crate::display::color::Scaled255;
use crate::model::material::Material;
use crate::model::rgb::Rgb;
use crate::model::scene::Scene;
use crate::model::vec3::V3;
use crate::trace::interval::Interval;
use crate::trace::{plane, sphere};
use embedded_graphics_core::pixelcolor::Rgb888;
use fixed::types::{I32F32, U1F31};

/// A surface's [`Material`] in the tracer's format, made where a pixel
/// needs it.
#[derive(Clone, Copy, Debug, Default)]
struct Finish<T> {
    /// `k_s`.
    specular: T,
    /// `p`.
    shininess: u8,
    /// `k_r`.
    mirror: T,
    /// `1 − k_r`.
    keep: T,
}

/// Every surface's material (the albedos are the frame's `Scaled255`
/// colours), for a frame with materials.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Materials<const N: usize> {
    spheres: [Material; N],
    table: Material,
}

/// Which surface a bounce leaves from: the one it must not meet.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Leaving {
    Sphere(usize),
    Table,
}

/// A hit with what shading it takes: the point, the unit normal, the
/// albedo, the finish and the surface.
struct Surface<T> {
    point: V3<T>,
    normal: V3<T>,
    albedo: [T; 3],
    finish: Option<Finish<T>>,
    from: Leaving,
}

fn unit<T: Real>(x: U1F31) -> T {
    T::from_i32f32(I32F32::from_bits((x.to_bits() as i64) << 1))
}

fn channels<T: Real>(rgb: Rgb) -> [T; 3] {
    [unit(rgb.r), unit(rgb.g), unit(rgb.b)]
}

/// A frame colour's albedo, linear ([`Scaled255::linear_q32`]).
fn linear<T: Real>(colour: &Scaled255) -> [T; 3] {
    colour
        .linear_q32()
        .map(|q32| T::from_i32f32(I32F32::from_bits(q32)))
}

impl<T: Real> Finish<T> {
    /// `None` for a plain material.
    fn new(material: &Material) -> Option<Self> {
        (!material.is_plain()).then(|| {
            let mirror = unit(material.mirror);
            Finish {
                specular: unit(material.specular),
                shininess: material.shininess,
                mirror,
                keep: T::ONE - mirror,
            }
        })
    }
}

impl<const N: usize> Materials<N> {
    /// The scene's materials, or `None` if every surface is plain.
    pub(crate) fn new(scene: &Scene<N>) -> Option<Self> {
        (!scene.is_plain()).then(|| Self {
            spheres: scene.spheres().map(|sphere| sphere.material),
            table: scene.table().map_or(Material::PLAIN, |t| t.material),
        })
    }
}

/// `√x` for `x ≥ 0`, as the discriminant `0² − (−1)·x` (the format's own
/// root).
fn root<T: Real>(x: T) -> Option<T> {
    T::root_disc(-T::ONE, T::ZERO, x)
}

/// `n` if each component is within ±2, else `None`: a normal off by more
/// than its own length (a ray grazing a sphere of a few `DELTA`, whose hit
/// is that far off), whose pixel is shaded plain, and a bounce that meets
/// it shows the sky. Within it, every product stays in range: `|n| < 2√3`,
/// so a bounce leaves at under `(1 + 2|n|²)·|D|`, 25 times `|D|` (`A`
/// under 2.3·10⁶, `B` under 2·10⁷, `B²` and `A·C` under 10¹⁵: inside
/// `I32F32` and `I64F64`), and what it meets is still on a surface.
fn bounded_normal<T: Real>(n: V3<T>) -> Option<V3<T>> {
    let two = T::ONE.mul_int(2);
    let within = |x: T| x.abs() <= two;
    (within(n.x) && within(n.y) && within(n.z)).then_some(n)
}

/// Each channel `round(clamp(c, 0, 1)·255)`.
fn rgb888<T: Real>(colour: [T; 3]) -> Rgb888 {
    let level = |c: T| {
        let q31 = u64::from(clamp_unit(c).to_unit_q31());
        ((q31 * 255 + (1 << 30)) >> 31) as u8
    };
    Rgb888::new(level(colour[0]), level(colour[1]), level(colour[2]))
}

/// `x` clamped to [0, 1].
fn clamp_unit<T: Real>(x: T) -> T {
    if x < T::ZERO {
        T::ZERO
    } else if x > T::ONE {
        T::ONE
    } else {
        x
    }
}

/// `xᵖ` by squaring, for `x` in [0, 1] (each product rounds once; the
/// result drifts at most `p` `DELTA` from the exact power of `x`).
fn power<T: Real>(x: T, p: u8) -> T {
    let (mut base, mut p, mut out) = (x, p, T::ONE);
    while p > 0 {
        if p & 1 == 1 {
            out = out * base;
        }
        base = base * base;
        p >>= 1;
    }
    out
}

impl<const N: usize, T: Real + Default> ExactRenderer<N, T> {
    /// The pixel along `dir` in a frame with materials (`None`: the sky).
    /// A plain surface is shaded by [`ExactRenderer::shade_hit`], as in a
    /// frame without.
    pub(super) fn trace_materials(&self, materials: &Materials<N>, dir: V3<T>) -> Option<Rgb888> {
        let hit = self.nearest(dir)?;
        let eye = self.basis.eye;
        let surface = self.surface(materials, eye, dir, hit);
        let Some(finish) = surface.as_ref().and_then(|s| s.finish) else {
            return self.shade_hit(dir, hit);
        };
        self.shade_surface(materials, &surface?, &finish, dir, true)
    }

    /// The colour of `surface`, the primary hit along `dir`, with its
    /// highlight and its bounce; its shadow ray only if `shadows`.
    fn shade_surface(
        &self,
        materials: &Materials<N>,
        surface: &Surface<T>,
        finish: &Finish<T>,
        dir: V3<T>,
        shadows: bool,
    ) -> Option<Rgb888> {
        let inv_len = T::ONE.checked_div(root(dir.dot(dir))?)?;
        let (diffuse, highlight) = self.shade_local(surface, finish, dir, inv_len, shadows);
        let mut colour = diffuse.map(|c| c + highlight);
        if finish.mirror > T::ZERO {
            let n = surface.normal;
            let bounce_dir = dir.sub(n.scale((dir.dot(n)).mul_int(2)));
            let bounce = self.bounce(materials, surface, bounce_dir, inv_len);
            for ((c, d), b) in colour.iter_mut().zip(diffuse).zip(bounce) {
                *c = finish.keep * d + highlight + finish.mirror * b;
            }
        }
        Some(rgb888(colour))
    }

    /// Pixel `(col, row)` of a frame with materials, whose nearest hit is
    /// sphere `index`, which no other sphere can shadow (the default
    /// renderer's glint spheres, `scan/glint.rs`):
    /// [`trace_materials`](Self::trace_materials)'s colour without the
    /// other surfaces' intersections and the primary's shadow ray, which
    /// cannot change it (a mirror's bounce is traced in full). `None` if
    /// the ray misses the sphere (the caller traces the pixel).
    pub(crate) fn glint_pixel(&self, index: usize, (col, row): (u32, u32)) -> Option<Rgb888> {
        let materials = self.materials.as_ref()?;
        let dir = self
            .basis
            .direction(self.basis.row_base(row as i32), col as i32);
        let sphere = self.spheres.get(index)?;
        let a = dir.dot(dir);
        let t = sphere::intersect(a, dir.dot(sphere.oc), sphere.c, Interval::primary())?;
        let hit = Hit::Sphere { index, t };
        let surface = self.surface(materials, self.basis.eye, dir, hit)?;
        let finish = surface.finish?;
        self.shade_surface(materials, &surface, &finish, dir, false)
    }

    /// Sphere `index`'s material and albedo (Q32 per channel,
    /// [`Scaled255::linear_q32`]) in a frame with materials: what the
    /// default renderer's highlight pixels shade with (`scan/highlight.rs`).
    pub(crate) fn sphere_finish(&self, index: usize) -> Option<(Material, [i64; 3])> {
        let material = *self.materials.as_ref()?.spheres.get(index)?;
        Some((material, self.spheres.get(index)?.colour.linear_q32()))
    }

    /// The table's material in a frame with materials (`None` without
    /// any, or without a table).
    pub(crate) fn table_material(&self) -> Option<Material> {
        self.table.as_ref()?;
        Some(self.materials.as_ref()?.table)
    }

    /// The colour the reflected ray from `from` along `dir` (as long as
    /// the primary ray: `1/|dir|` is `inv_len`) brings back: the local
    /// colour of what it meets first, or the sky in its direction.
    fn bounce(
        &self,
        materials: &Materials<N>,
        from: &Surface<T>,
        dir: V3<T>,
        inv_len: T,
    ) -> [T; 3] {
        let seen = self
            .nearest_from(from.point, dir, from.from)
            .and_then(|hit| self.surface(materials, from.point, dir, hit));
        match seen {
            Some(surface) => {
                let finish = surface.finish.unwrap_or_default();
                let (diffuse, highlight) = self.shade_local(&surface, &finish, dir, inv_len, true);
                diffuse.map(|c| clamp_unit(c + highlight))
            }
            None => {
                let up = clamp_unit(dir.y * inv_len);
                let (zenith, horizon) = (channels::<T>(self.zenith), channels::<T>(self.horizon));
                let mut sky = horizon;
                for (s, z) in sky.iter_mut().zip(zenith) {
                    *s = *s + (z - *s) * up;
                }
                sky
            }
        }
    }

    /// The diffuse term `albedo·(k_a + (1 − k_a)·max(0, n·L)·s)` per
    /// channel, and the highlight `k_s·s·max(0, R·V)ᵖ`, seen along `dir`
    /// (`1/|dir|` is `inv_len`); the shadow ray (`s`) only if `shadows`
    /// (else `s = 1`).
    fn shade_local(
        &self,
        surface: &Surface<T>,
        finish: &Finish<T>,
        dir: V3<T>,
        inv_len: T,
        shadows: bool,
    ) -> ([T; 3], T) {
        let n = surface.normal;
        let n_dot_l = n.dot(self.light);
        let lit = n_dot_l > T::ZERO && !(shadows && self.shadowed(surface.point, surface.except()));
        let mut k = self.ambient;
        let mut highlight = T::ZERO;
        if lit {
            k = k + self.diffuse * clamp_unit(n_dot_l);
            if finish.specular > T::ZERO {
                // R·V = (L·D − 2(n·L)(n·D))/|D|, R = 2(n·L)n − L, V = −D/|D|.
                let r_dot_v = (self.light.dot(dir) - (n_dot_l * n.dot(dir)).mul_int(2)) * inv_len;
                if r_dot_v > T::ZERO {
                    highlight = finish.specular * power(clamp_unit(r_dot_v), finish.shininess);
                }
            }
        }
        (surface.albedo.map(|a| a * k), highlight)
    }

    /// The nearest hit along `origin + t·dir`, `t > 0`, of any surface but
    /// `except` (the one the ray leaves).
    fn nearest_from(&self, origin: V3<T>, dir: V3<T>, except: Leaving) -> Option<Hit<T>> {
        let a = dir.dot(dir);
        let mut range = Interval::primary();
        let mut hit = None;
        for (index, sphere) in self.spheres.iter().enumerate() {
            if except == Leaving::Sphere(index) {
                continue;
            }
            let oc = origin.sub(sphere.centre);
            let c = oc.dot(oc) - sphere.radius_sq;
            if let Some(t) = sphere::intersect(a, dir.dot(oc), c, range) {
                range.max = t;
                hit = Some(Hit::Sphere { index, t });
            }
        }
        if let (Some(table), false) = (&self.table, except == Leaving::Table) {
            if let Some(t) = plane::intersect(origin.y - table.height, dir.y, range) {
                let x = origin.x + t * dir.x;
                let z = origin.z + t * dir.z;
                if x.abs() <= table.half_extent && z.abs() <= table.half_extent {
                    hit = Some(Hit::Table {
                        t,
                        x,
                        z,
                        colour: table.even,
                    });
                }
            }
        }
        hit
    }

    /// What `hit` (along `origin + t·dir`) shades with.
    fn surface(
        &self,
        materials: &Materials<N>,
        origin: V3<T>,
        dir: V3<T>,
        hit: Hit<T>,
    ) -> Option<Surface<T>> {
        Some(match hit {
            Hit::Sphere { index, t } => {
                let sphere = self.spheres.get(index)?;
                let step = dir.scale(t);
                // P − centre = (origin − centre) + t·D.
                let offset = origin.sub(sphere.centre).add(step);
                Surface {
                    point: origin.add(step),
                    normal: bounded_normal(offset.scale(sphere.inv_radius))?,
                    albedo: linear(&sphere.colour),
                    finish: Finish::new(materials.spheres.get(index)?),
                    from: Leaving::Sphere(index),
                }
            }
            Hit::Table { x, z, .. } => {
                let table = self.table.as_ref()?;
                let even = (x.floor_i32() + z.floor_i32()) & 1 == 0;
                Surface {
                    point: V3::new(x, table.height, z),
                    normal: V3::new(T::ZERO, T::ONE, T::ZERO),
                    albedo: linear(if even { &table.even } else { &table.odd }),
                    finish: Finish::new(&materials.table),
                    from: Leaving::Table,
                }
            }
        })
    }
}

impl<T> Surface<T> {
    /// The sphere its shadow test leaves out (the table casts none).
    fn except(&self) -> Option<usize> {
        match self.from {
            Leaving::Sphere(index) => Some(index),
            Leaving::Table => None,
        }
    }
}
