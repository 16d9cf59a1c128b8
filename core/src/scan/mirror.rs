//! A mirror sphere's pixel from the pixel loop's state: its normal from
//! the stepped root, and its bounce traced in 32-bit fixed point, without
//! the sphere's intersection. Made once a frame ([`Mirrors`]), for the
//! glint loop's mirror spheres (no shadow tests, `glint`).
//!
//! The colour is the exact path's (`trace/exact/material.rs`, the README's
//! spec): `(1 − k_r)·albedo·k + h + k_r·bounce`, each channel clamped to
//! [0, 1] and rounded once to 255 levels, where the bounce is what the
//! reflected ray `R = D − 2(D·n)·n` meets first (another sphere or the
//! table, with its own highlight and its hard shadow), or the sky in its
//! direction. Only the formats differ.
//!
//! # The normal
//! With `oc = eye − centre`, `b = −oc·D` and the near hit's `t·A = b −
//! √disc`, where `√disc/r = κ·√(1 − ξ²)` (`glint`), the normal is
//!
//! `n = (oc + t·D)/r = oc/r + τ·D`, `τ = t/r = (b/r − κ·√(1 − ξ²))/A`.
//!
//! `oc/r` is taken once a frame in Q26 (under 15 in size, so `|b/r|` is
//! under 15√2), `1/A = y²` from [`ray`] (within 1.3·10⁻⁸ relative), and
//! the root from the circle table where it is at least 1/4 (within
//! 4.8·10⁻⁵: the table's 7.8·10⁻⁶ and Q15 cut, and `ξ`'s stepping times
//! the slope, under 3.97), from [`rim_root`] below that (within 1.5·10⁻⁴
//! at its least, 1/64). So `τ` is within `κ·y²` times the root's error
//! plus a few 2⁻²⁶, and each component of `n` within `|D|` times that:
//! under 7·10⁻⁵ where the root is at least 1/4, 2.2·10⁻⁴ at 1/64. Where
//! the mirror's own highlight may show (`c` within 2⁻¹⁰ of its `c₀`), the
//! normal is taken again from the refined root (`highlight::refined_root`,
//! 1.2·10⁻⁸): `k_s·p·δc` would move a sharp highlight by levels at 7·10⁻⁵.
//! There, a root under 1/4 is traced. The
//! terms `oc/r` and `τ·D` are each up to 15√2 in size and cancel to
//! `|n| = 1`: their cuts to Q26 (2⁻²⁶ each) are what that costs. Every
//! product is [`wrapping_mul_q30`] (within six units) or exact.
//!
//! # The bounce
//! From `P = c + r·n` along the unit `R̂ = R·y` (within `2|D|·δn`, under
//! 1.4·10⁻⁴), in Q16 positions (a validated scene's coordinates are
//! within ±1024, so every position and distance here is under 2¹³) and
//! Q30 directions:
//! - another sphere: `q = P − c_j`, `β = −q·R̂`, `γ = |q|² − r_j²` (Q32),
//!   the near root `s = β − √(β² − γ)` (or the far one where `P` is inside
//!   the sphere), the root from [`rim`] (1.6·10⁻⁵ relative); a sphere
//!   apart from the mirror is met only where `β > 0`;
//! - the table: `s = (h − P_y)/R̂_y` from the reciprocal table
//!   ([`recip`], 1.2·10⁻⁶ relative), `x` and `z` there, its parity and
//!   extent;
//! - the nearest of those (the table where they tie, as the exact path
//!   keeps it), shaded with its shadow ray (every other sphere's `γ < 0`,
//!   or `β < 0` with `β² ≥ γ`, `β = L·(Q − c_k)`) and its highlight.
//!
//! `P` is within `2⁻¹⁵ + r·δn` of the exact hit, so a point the bounce
//! meets at distance `s` is within about `2⁻¹⁵ + r·δn + s·1.4·10⁻⁴`, and
//! where it meets a sphere of radius `r_j`, its normal within that over
//! `r_j`. A pixel whose reflection is farther than that from an edge (of
//! an object, a checker square or a shadow) takes the exact path's
//! surface, its colour within `255·(1 − k_a)·k_r` times that normal's
//! error of the exact path's: 0.1 of an 8-bit level at `s = 2` and
//! `r_j = 1`, a hundredth of a 5-bit step. The accuracy tests hold it to
//! the bar, with the edge rule for edges seen in a reflection
//! (`tests/tests/materials.rs`). A frame outside these formats (`|oc|/r`
//! of 15 or more, a radius under 1/64) leaves its mirror pixels to the
//! exact path, as is a pixel where a value leaves them.

use crate::arith::lut::{recip, rim};
use crate::arith::wide::{mul_i32_wide, mul_q32_wide, mul_u32_wide, wrapping_mul_q30};
use crate::model::material::Material;
use crate::model::rgb::Rgb;
use crate::model::vec3::V3;
use crate::scan::glint;
use crate::scan::highlight::{newton_root, one_minus_xi_sq, power_q30, ray, refined_root, Stepped};
use crate::trace::exact::{ExactRenderer, PreparedSphere};
use embedded_graphics_core::pixelcolor::Rgb888;
use fixed::types::I32F32;

/// 1 in Q30.
const ONE: i64 = 1 << 30;

/// The least radius the bounce's formats take: 1/64 (`1/r` under 2¹⁵ in
/// Q16).
const MIN_RADIUS: I32F32 = I32F32::lit("0.015625");

/// A surface's shading constants: the albedo per channel (Q30, from
/// [`Scaled255::linear_q32`](crate::display::color::Scaled255::linear_q32)
/// cut by two bits), `k_s` (Q30) and `p`.
#[derive(Clone, Copy, Debug, Default)]
struct Look {
    albedo: [i32; 3],
    specular: u32,
    /// `c₀` ([`glint::shows_from`], Q30): below it the highlight, under
    /// 2⁻¹⁵ (a hundred-and-twenty-eighth of an 8-bit level), is left out,
    /// as the glint bound leaves it out; `i32::MAX` for none.
    shows_from: i32,
    shininess: u8,
}

impl Look {
    fn new(albedo: [i64; 3], material: &Material) -> Self {
        let shows_from = glint::shows_from(material).and_then(|c| i32::try_from(c).ok());
        Self {
            // (An albedo is at most 2³² in Q32.)
            albedo: albedo.map(|a| (a.clamp(0, 1 << 32) >> 2) as i32),
            specular: material.specular.to_bits() >> 1,
            shows_from: shows_from.unwrap_or(i32::MAX),
            shininess: material.shininess,
        }
    }
}

/// A sphere as the bounce meets it: centre (Q16), `r²` (Q32), `1/r` (Q16).
#[derive(Clone, Copy, Debug, Default)]
struct Body {
    centre: [i32; 3],
    radius_sq: i64,
    inv_radius: i32,
    look: Look,
    /// A square on the table's plane that holds the sphere's shadow there
    /// (Q16: its centre's `x` and `z`, and its half side), for the table
    /// points' shadow rays.
    shadow: [i32; 3],
}

/// The table as the bounce meets it: its height and half extent (Q16),
/// and the even and odd squares' looks.
#[derive(Clone, Copy, Debug)]
struct Floor {
    height: i32,
    half: i32,
    looks: [Look; 2],
}

/// A frame's surfaces in the bounce's formats.
#[derive(Clone, Copy, Debug)]
struct Bounce<const N: usize> {
    bodies: [Body; N],
    floor: Option<Floor>,
    /// `L`, Q30.
    light: [i32; 3],
    /// `k_a` and `1 − k_a`, Q30.
    ambient: u32,
    diffuse: u32,
    /// The sky's zenith and horizon, Q30 per channel.
    zenith: [i64; 3],
    horizon: [i64; 3],
}

/// A square on the plane `y = h` that holds every point whose light ray
/// (toward `L`) meets `sphere`, Q16 (centre `x`, `z` and half side): the
/// ball's projection along `L`, `Q = P − ((P_y − h)/L_y)·L`, is within
/// `r·(1 + 1/L_y)` of the centre's, plus two units for the cuts. `None`
/// for a light under 2⁻⁸ above the plane (the plane is then hardly lit,
/// and every point takes the whole test) or a value out of Q16.
fn shadow_square(
    sphere: &PreparedSphere<I32F32>,
    height: I32F32,
    light: V3<I32F32>,
) -> Option<[i32; 3]> {
    if light.y < I32F32::lit("0.00390625") {
        return None;
    }
    let over = (sphere.centre.y - height).checked_div(light.y)?;
    let x = sphere.centre.x.checked_sub(over.checked_mul(light.x)?)?;
    let z = sphere.centre.z.checked_sub(over.checked_mul(light.z)?)?;
    let reach = sphere
        .radius
        .checked_add(sphere.radius.checked_div(light.y)?)?;
    Some([q16(x)?, q16(z)?, q16(reach)?.checked_add(2)?])
}

/// Whether two spheres' balls meet or touch (one inside the other meets
/// it): `|c₁ − c₂| ≤ r₁ + r₂`, in Q64 (under 2⁸⁰ for a scene's ±1024).
fn meet(one: &PreparedSphere<I32F32>, other: &PreparedSphere<I32F32>) -> bool {
    let gap = other.centre.sub(one.centre);
    let reach = other.radius + one.radius;
    let square = |x: I32F32| mul_q32_wide(x, x);
    square(gap.x) + square(gap.y) + square(gap.z) <= square(reach)
}

/// A mirror sphere: `oc/r` (Q26), its radius (Q16), `k_r` (Q30), and
/// which spheres are apart from it (their balls do not [`meet`], so every
/// bounce starts outside them).
#[derive(Clone, Copy, Debug)]
struct Mirror<const N: usize> {
    oc_r: [i32; 3],
    radius: i32,
    mirror: u32,
    /// `(1 − k_r)·albedo` per channel (Q30).
    kept: [i32; 3],
    apart: [bool; N],
}

/// A frame's mirror spheres and the surfaces their bounces meet, made
/// once a frame (`None` without a mirror, or outside the formats).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Mirrors<const N: usize> {
    frame: Bounce<N>,
    spheres: [Option<Mirror<N>>; N],
}

/// `x` (Q32) in Q16, if it is under 2¹⁴ in size.
fn q16(x: I32F32) -> Option<i32> {
    let bits = x.to_bits() >> 16;
    (bits.unsigned_abs() < 1 << 30).then_some(bits as i32)
}

/// `x` (Q32) in Q30, if it is under 2 in size.
fn q30(x: I32F32) -> Option<i32> {
    i32::try_from(x.to_bits() >> 2).ok()
}

/// `Σ aᵢ·bᵢ` with every bit (the sum of three 64-bit products).
#[inline(always)]
fn dot(a: [i32; 3], b: [i32; 3]) -> i64 {
    mul_i32_wide(a[0], b[0]) + mul_i32_wide(a[1], b[1]) + mul_i32_wide(a[2], b[2])
}

/// `Σ aᵢ·bᵢ/2³⁰` by [`wrapping_mul_q30`] (within 18 units below), for a sum and
/// products under `2^60.9` in size.
#[inline(always)]
fn dot_q30(a: [i32; 3], b: [i32; 3]) -> i32 {
    wrapping_mul_q30(a[0], b[0])
        .wrapping_add(wrapping_mul_q30(a[1], b[1]))
        .wrapping_add(wrapping_mul_q30(a[2], b[2]))
}

/// `√x` for `x ≥ 0` (an integer), to within 1.6·10⁻⁵ relative and a unit:
/// `x` scaled by `4ᵉ` into `[2²⁸, 2³⁰]` for [`rim`], the root by `2ᵉ`.
fn sqrt_u64(x: u64) -> u64 {
    if x == 0 {
        return 0;
    }
    // x = m·4^e with m in [2²⁸, 2³⁰): e = ⌈(bits − 30)/2⌉, at least −14.
    let bits = 64 - x.leading_zeros() as i32;
    let e = (bits - 29).div_euclid(2);
    let m = if e >= 0 { x >> (2 * e) } else { x << (-2 * e) } as u32;
    // √m = rim(m)·2¹⁵/2³⁰.
    let root = u64::from(rim(m));
    if e >= 0 {
        (root << e) >> 15
    } else {
        root >> (15 - e)
    }
}

/// The least root (Q30) [`rim_root`] takes: 1/64.
const RIM_ROOT_MIN: i64 = 1 << 24;

/// `√(1 − ξ²)` (Q30) at a pixel whose table root is under 1/4, for the
/// `ξ` of its stepped `s`: `q = 1 − ξ²` from `ξ` cut to Q30 (by up to two
/// units, which moves the root by `|ξ|/√(1 − ξ²)` times that), `√q` from
/// [`sqrt_u64`] (within 1.6·10⁻⁵ relative), then one Newton step
/// `r + (q − r²)/(2r)` (to within `1.3·10⁻¹⁰·r` and the reciprocal's
/// 1.2·10⁻⁶ of that step): within `|ξ|/√(1 − ξ²)·2⁻²⁹ + 10⁻⁹` (this
/// file's tests). The stepping's own error in `ξ` (`sphere_row.rs`) moves
/// it by the same factor: at the least root taken, 1/64, about 1.5·10⁻⁴.
/// `None` below it: the pixel is then within about `10⁻⁴·ρ` of the
/// silhouette, and traced.
fn rim_root(at: &Stepped) -> Option<i32> {
    let q = one_minus_xi_sq(at.s)?;
    let r0 = sqrt_u64(u64::try_from(q).ok()?) as i64;
    if r0 < RIM_ROOT_MIN {
        return None;
    }
    newton_root(q, r0 as i32)
}

impl<const N: usize> Mirrors<N> {
    /// The frame's mirrors; `None` if it has none, or where a value is
    /// outside the formats above.
    pub(crate) fn new(exact: &ExactRenderer<N>) -> Option<Self> {
        let mut spheres = [None; N];
        let mut any = false;
        for (index, slot) in spheres.iter_mut().enumerate() {
            let (material, _) = exact.sphere_finish(index)?;
            if material.mirror.to_bits() != 0 {
                *slot = Some(Mirror::new(exact, index)?);
                any = true;
            }
        }
        any.then_some(())?;
        Some(Self {
            frame: Bounce::new(exact)?,
            spheres,
        })
    }

    /// The colour of mirror sphere `index`'s pixel at `at` (see the
    /// module's doc); `None` where a value leaves its format (the caller
    /// traces it). Out of line, so that the glint loop keeps its
    /// registers.
    #[cold]
    #[inline(never)]
    pub(crate) fn shade(&self, index: usize, at: &Stepped) -> Option<Rgb888> {
        let mirror = self.spheres.get(index)?.as_ref()?;
        self.frame.shade(index, mirror, at)
    }
}

impl<const N: usize> Mirror<N> {
    /// The normal `n = oc/r + τ·D` at the pixel of `at` (its `D` and
    /// `y = 1/|D|`, Q30) from the root `root` (Q30), and the unit
    /// reflected direction `R̂ = (D − 2(D·n)·n)·y` (`|R| = |D|`, under √2).
    fn normal(
        &self,
        at: &Stepped,
        (d, y): ([i32; 3], u32),
        root: i32,
    ) -> Option<([i32; 3], [i32; 3])> {
        // b/r = −(oc/r)·D and κ·root in Q26, their difference over A.
        let b_r = -i64::from(dot_q30(self.oc_r, d));
        let chord = i64::from(wrapping_mul_q30(at.kappa, root) >> 4);
        let diff = i32::try_from(b_r - chord).ok()?;
        let y_sq = wrapping_mul_q30(y as i32, y as i32);
        let tau = wrapping_mul_q30(diff, y_sq);
        let mut n = [0i32; 3];
        for ((n, &oc_r), &d) in n.iter_mut().zip(&self.oc_r).zip(&d) {
            let q26 = i64::from(oc_r) + i64::from(wrapping_mul_q30(tau, d));
            *n = i32::try_from(q26 << 4).ok()?;
        }
        let n_d = dot_q30(n, d);
        let mut r = [0i32; 3];
        for ((r, &n), &d) in r.iter_mut().zip(&n).zip(&d) {
            let along =
                i32::try_from(i64::from(d) - 2 * i64::from(wrapping_mul_q30(n_d, n))).ok()?;
            *r = wrapping_mul_q30(along, y as i32);
        }
        Some((n, r))
    }

    /// Mirror sphere `index`'s terms.
    fn new(exact: &ExactRenderer<N>, index: usize) -> Option<Self> {
        let sphere = exact.spheres.get(index)?;
        let (material, albedo) = exact.sphere_finish(index)?;
        let apart = exact.spheres.each_ref().map(|other| !meet(sphere, other));
        let oc_r = sphere.oc.scale(sphere.inv_radius);
        let q26 = |x: I32F32| {
            let bits = x.to_bits() >> 6;
            (bits.unsigned_abs() < 15 << 26).then_some(bits as i32)
        };
        let mirror = material.mirror.to_bits() >> 1;
        let keep = (1 << 30) - mirror as i32;
        // (An albedo is at most 2³² in Q32.)
        let kept = albedo.map(|a| wrapping_mul_q30((a.clamp(0, 1 << 32) >> 2) as i32, keep));
        Some(Self {
            oc_r: [q26(oc_r.x)?, q26(oc_r.y)?, q26(oc_r.z)?],
            radius: q16(sphere.radius)?,
            mirror,
            kept,
            apart,
        })
    }
}

impl<const N: usize> Bounce<N> {
    /// The frame's surfaces; `None` where a value is outside the formats
    /// above.
    fn new(exact: &ExactRenderer<N>) -> Option<Self> {
        let mut bodies = [Body::default(); N];
        for (i, (body, sphere)) in bodies.iter_mut().zip(&exact.spheres).enumerate() {
            let (material, albedo) = exact.sphere_finish(i)?;
            // r ≥ 1/64: 1/r ≤ 64, under 2¹⁵ in Q16.
            if sphere.radius < MIN_RADIUS {
                return None;
            }
            *body = Body {
                centre: [
                    q16(sphere.centre.x)?,
                    q16(sphere.centre.y)?,
                    q16(sphere.centre.z)?,
                ],
                radius_sq: sphere.radius_sq.to_bits(),
                inv_radius: q16(sphere.inv_radius)?,
                look: Look::new(albedo, &material),
                shadow: exact
                    .table
                    .as_ref()
                    .and_then(|table| shadow_square(sphere, table.height, exact.light))
                    .unwrap_or([0, 0, i32::MAX]),
            };
        }
        let floor = match exact.table.as_ref() {
            Some(table) => {
                let material = exact.table_material()?;
                Some(Floor {
                    height: q16(table.height)?,
                    half: q16(table.half_extent)?,
                    looks: [table.even, table.odd].map(|c| Look::new(c.linear_q32(), &material)),
                })
            }
            None => None,
        };
        let unsigned = |x: I32F32| u32::try_from(x.to_bits() >> 2).ok();
        let channels = |rgb: Rgb| [rgb.r, rgb.g, rgb.b].map(|c| i64::from(c.to_bits() >> 1));
        let light = exact.light;
        Some(Self {
            bodies,
            floor,
            light: [q30(light.x)?, q30(light.y)?, q30(light.z)?],
            ambient: unsigned(exact.ambient)?,
            diffuse: unsigned(exact.diffuse)?,
            zenith: channels(exact.zenith),
            horizon: channels(exact.horizon),
        })
    }

    /// The colour of `mirror`'s pixel (sphere `index`) at `at`.
    fn shade(&self, index: usize, mirror: &Mirror<N>, at: &Stepped) -> Option<Rgb888> {
        let (d, _, y) = ray(at)?;
        // The table's root where it is at least 1/4 (within 4.8·10⁻⁵),
        // else from `rim_root`.
        let root = match at.root << 15 {
            root if root >= 1 << 28 => root,
            _ => rim_root(at)?,
        };
        let (mut n, mut r) = mirror.normal(at, (d, y), root)?;
        // The mirror's own highlight is seen along the primary ray: its
        // `R·V` is `L·R̂`. Where it may show (`c` within 2⁻¹⁰ of `c₀`, far
        // more than this normal's error moves it), `k_s·p·δc` needs `c`
        // to 10⁻⁵ or so, as `highlight` takes it: the normal again from
        // the refined root (on the rim, under 1/4, the pixel is traced).
        let own = &self.bodies.get(index)?.look;
        if i64::from(own.shows_from) <= ONE
            && i64::from(dot_q30(self.light, r)) >= i64::from(own.shows_from) - (1 << 20)
        {
            (n, r) = mirror.normal(at, (d, y), refined_root(at)?)?;
        }
        let n_l = dot_q30(n, self.light);
        let (k, highlight) = self.local(own, n_l, || dot_q30(self.light, r).into(), true);
        // P = c + r·n.
        let centre = self.bodies.get(index)?.centre;
        let mut p = [0i32; 3];
        for ((p, &c), &n) in p.iter_mut().zip(&centre).zip(&n) {
            *p = c.wrapping_add(wrapping_mul_q30(mirror.radius, n));
        }
        let bounce = self.bounce((index, mirror), p, r);
        let level = |(&kept, bounce): (&i32, &i64)| {
            let kept = i64::from(wrapping_mul_q30(kept, k as i32));
            let seen = i64::from(wrapping_mul_q30(mirror.mirror as i32, *bounce as i32));
            // In Q24, so that the product by 255 is a 32-bit one (as
            // `highlight`'s): the cut moves the level by under 2⁻¹⁶.
            let c = ((kept + highlight + seen).clamp(0, ONE) >> 6) as u32;
            ((c * 255 + (1 << 23)) >> 24) as u8
        };
        let mut out = [0u8; 3];
        for (out, pair) in out.iter_mut().zip(mirror.kept.iter().zip(&bounce)) {
            *out = level(pair);
        }
        Some(Rgb888::new(out[0], out[1], out[2]))
    }

    /// `k = k_a + (1 − k_a)·min(n·L, 1)` where lit (`n·L > 0` and `lit`),
    /// else `k_a`, and the highlight `k_s·cᵖ` with `c = L·R̂ − 2(n·L)(n·R̂)`
    /// (`R·V` seen along `R̂`'s ray), both Q30.
    fn local(&self, look: &Look, n_l: i32, c: impl FnOnce() -> i64, lit: bool) -> (u32, i64) {
        let mut k = self.ambient;
        let mut highlight = 0;
        if lit && n_l > 0 {
            let n_l = n_l.min(1 << 30);
            k += wrapping_mul_q30(self.diffuse as i32, n_l) as u32;
            if i64::from(look.shows_from) <= ONE {
                let c = c();
                if c >= i64::from(look.shows_from) {
                    let c = c.min(ONE) as i32;
                    let power = power_q30(c, look.shininess);
                    highlight = i64::from(wrapping_mul_q30(look.specular as i32, power));
                }
            }
        }
        (k.min(1 << 30), highlight)
    }

    /// What the ray from `p` (Q16) along the unit `r` (Q30) meets first,
    /// as its local colour (each channel clamped to [0, 1]), or the sky,
    /// Q30 per channel.
    fn bounce(&self, (index, mirror): (usize, &Mirror<N>), p: [i32; 3], r: [i32; 3]) -> [i64; 3] {
        // The nearest hit's distance (Q16) and what it is.
        let mut nearest: Option<(i64, Seen)> = None;
        for (j, body) in self.bodies.iter().enumerate() {
            if j == index {
                continue;
            }
            let q = [0, 1, 2].map(|i| p[i].wrapping_sub(body.centre[i]));
            let beta = -i64::from(dot_q30(q, r));
            // From outside a sphere (always, for one apart from the
            // mirror), a ray along which it is not ahead misses it.
            if beta <= 0 && mirror.apart.get(j).copied().unwrap_or(false) {
                continue;
            }
            let gamma = dot(q, q) - body.radius_sq;
            // |β| ≤ |q| < 2¹³ in Q16, so it and its square fit.
            let disc = mul_i32_wide(beta as i32, beta as i32) - gamma;
            if disc < 0 {
                continue;
            }
            let root = sqrt_u64(disc as u64) as i64;
            let s = if beta - root > 0 {
                beta - root
            } else {
                beta + root
            };
            if s > 0 && nearest.is_none_or(|(best, _)| s < best) {
                nearest = Some((s, Seen::Sphere(j)));
            }
        }
        if let Some(floor) = &self.floor {
            if let Some((s, x, z)) = self.table_hit(floor, p, r) {
                if nearest.is_none_or(|(best, _)| s <= best) {
                    nearest = Some((s, Seen::Table(x, z)));
                }
            }
        }
        match nearest {
            Some((s, Seen::Sphere(j))) => self.sphere_colour(j, p, r, s).unwrap_or_default(),
            Some((_, Seen::Table(x, z))) => self.floor_colour(x, z, r).unwrap_or_default(),
            None => {
                let up = i64::from(r[1]).clamp(0, ONE);
                [0, 1, 2].map(|i| {
                    let (z, h) = (self.zenith[i], self.horizon[i]);
                    h + i64::from(wrapping_mul_q30((z - h) as i32, up as i32))
                })
            }
        }
    }

    /// Where the ray meets the table's plane inside its extent: the
    /// distance (Q16) and `x`, `z` there (Q16).
    fn table_hit(&self, floor: &Floor, p: [i32; 3], r: [i32; 3]) -> Option<(i64, i64, i64)> {
        let rise = i64::from(floor.height) - i64::from(p[1]);
        let r_y = r[1];
        if rise == 0 || r_y == 0 || (rise < 0) != (r_y < 0) {
            return None;
        }
        // 1/|R̂_y| as 2^sh/(|R̂_y|·2^sh), the product in [1, 2) (Q30).
        let magnitude = r_y.unsigned_abs();
        let shift = magnitude.leading_zeros() - 1;
        let inv = u64::from(recip(magnitude << shift)); // Q31
                                                        // s = |rise|·inv·2^sh/2³¹ (Q16); past 2¹⁵ it is off any table.
        let product = mul_u32_wide(rise.unsigned_abs() as u32, inv as u32);
        let s = product >> (31 - shift);
        if s >= 1 << 30 {
            return None;
        }
        let s = s as i64;
        let x = i64::from(p[0]) + i64::from(wrapping_mul_q30(s as i32, r[0]));
        let z = i64::from(p[2]) + i64::from(wrapping_mul_q30(s as i32, r[2]));
        let half = i64::from(floor.half);
        (x.abs() <= half && z.abs() <= half).then_some((s, x, z))
    }

    /// Sphere `j`'s colour where the ray from `p` along `r` meets it, at
    /// distance `s` (Q16).
    fn sphere_colour(&self, j: usize, p: [i32; 3], r: [i32; 3], s: i64) -> Option<[i64; 3]> {
        let body = self.bodies.get(j)?;
        let s = i32::try_from(s).ok()?;
        let mut point = [0i32; 3];
        let mut n = [0i32; 3];
        for i in 0..3 {
            let along = wrapping_mul_q30(s, r[i]);
            point[i] = p[i].wrapping_add(along);
            // (P − c)·(1/r): Q16·Q16 → Q32, to Q30.
            let offset = point[i].wrapping_sub(body.centre[i]);
            n[i] = i32::try_from(mul_i32_wide(offset, body.inv_radius) >> 2).ok()?;
        }
        let n_l = dot_q30(n, self.light);
        let lit = n_l > 0 && !self.shadowed(point, Some(j));
        Some(self.seen(&body.look, n_l, r, n, lit))
    }

    /// The table's colour at `x`, `z` (Q16) seen along `r`.
    fn floor_colour(&self, x: i64, z: i64, r: [i32; 3]) -> Option<[i64; 3]> {
        let floor = self.floor.as_ref()?;
        let even = ((x >> 16) + (z >> 16)) & 1 == 0;
        let look = floor.looks.get(usize::from(!even))?;
        let point = [i32::try_from(x).ok()?, floor.height, i32::try_from(z).ok()?];
        let n_l = self.light[1];
        let lit = n_l > 0 && !self.shadowed(point, None);
        Some(self.seen(look, n_l, r, [0, 1 << 30, 0], lit))
    }

    /// A surface's colour seen in the mirror: `min(1, albedo·k + h)`.
    fn seen(&self, look: &Look, n_l: i32, r: [i32; 3], n: [i32; 3], lit: bool) -> [i64; 3] {
        let (k, highlight) = self.local(look, n_l, || self.r_dot_v(n_l, r, n), lit);
        look.albedo.map(|albedo| {
            let diffuse = i64::from(wrapping_mul_q30(albedo, k as i32));
            (diffuse + highlight).min(ONE)
        })
    }

    /// `R·V = L·R̂ − 2(n·L)(n·R̂)` seen along `r` (Q30) at a normal `n`.
    fn r_dot_v(&self, n_l: i32, r: [i32; 3], n: [i32; 3]) -> i64 {
        let n_r = dot_q30(n, r);
        i64::from(dot_q30(self.light, r)) - 2 * i64::from(wrapping_mul_q30(n_l, n_r))
    }

    /// Whether a sphere other than `except` lies on the light ray from
    /// `point` (Q16).
    fn shadowed(&self, point: [i32; 3], except: Option<usize>) -> bool {
        self.bodies.iter().enumerate().any(|(k, body)| {
            if Some(k) == except {
                return false;
            }
            // A table point outside the square of its shadow: lit by it.
            if except.is_none() {
                let [x, z, half] = body.shadow;
                let off = |p: i32, c: i32| (i64::from(p) - i64::from(c)).abs() > i64::from(half);
                if off(point[0], x) || off(point[2], z) {
                    return false;
                }
            }
            let o = [0, 1, 2].map(|i| point[i].wrapping_sub(body.centre[i]));
            let gamma = dot(o, o) - body.radius_sq;
            if gamma < 0 {
                return true;
            }
            let beta = dot_q30(self.light, o);
            beta < 0 && mul_i32_wide(beta, beta) >= gamma
        })
    }
}

/// What a bounce meets.
#[derive(Clone, Copy, Debug)]
enum Seen {
    Sphere(usize),
    /// The table at `x`, `z` (Q16).
    Table(i64, i64),
}

#[cfg(test)]
mod tests {
    use super::{rim_root, shadow_square, sqrt_u64, RIM_ROOT_MIN};
    use crate::model::scene::Scene;
    use crate::model::scenes;
    use crate::scan::highlight::Stepped;
    use crate::trace::exact::ExactRenderer;
    use crate::xorshift::xorshift64;
    use fixed::types::I32F32;

    /// 2³⁰ in `f64`.
    const Q30: f64 = (1u64 << 30) as f64;

    /// Every point of each sphere's ball, carried along `L` to the table's
    /// plane, is inside its shadow square, for the gallery's lights and
    /// spheres (one sunk through the plane among them).
    #[test]
    fn the_shadow_square_holds_the_shadow() {
        fn check<const N: usize>(scene: &Scene<N>) {
            let size = embedded_graphics_core::prelude::Size::new(32, 32);
            let exact = ExactRenderer::new(scene, size).expect("a gallery scene");
            let (table, light) = (exact.table.as_ref().expect("a table"), exact.light);
            let f = |x: I32F32| x.to_num::<f64>();
            let l = [f(light.x), f(light.y), f(light.z)];
            let h = f(table.height);
            let mut next = xorshift64(0x510E_527F_ADE6_82D1);
            let mut unit = move || (next() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0;
            for sphere in &exact.spheres {
                let [x0, z0, half] = shadow_square(sphere, table.height, light).expect("a square");
                let (c, r) = (
                    [sphere.centre.x, sphere.centre.y, sphere.centre.z].map(f),
                    f(sphere.radius),
                );
                for _ in 0..20_000 {
                    let u = [unit(), unit(), unit()];
                    let len = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt().max(1.0);
                    let p = [0, 1, 2].map(|i| c[i] + r * u[i] / len);
                    let t = (p[1] - h) / l[1];
                    let (x, z) = (p[0] - t * l[0], p[2] - t * l[2]);
                    let q16 = |v: f64| v * 65536.0;
                    let inside = |v: f64, c: i32| (q16(v) - f64::from(c)).abs() <= f64::from(half);
                    assert!(
                        inside(x, x0) && inside(z, z0),
                        "{x} {z} against {x0} {z0} ± {half}"
                    );
                }
            }
        }
        check(&scenes::TABLE);
        check(&scenes::SNOWMAN);
        check(&scenes::SUNK);
        check(&scenes::DOZEN);
        check(&scenes::CHROME);
    }

    #[test]
    fn the_root_is_within_its_bound() {
        let mut next = xorshift64(0xBB67_AE85_84CA_A73B);
        let inputs = (0..200_000).map(|i| next() >> (i % 64));
        for x in inputs.chain([0, 1, 2, 3, 4, u64::MAX, 1 << 62, (1 << 60) - 1]) {
            let exact = (x as f64).sqrt();
            let got = sqrt_u64(x) as f64;
            assert!(
                (got - exact).abs() <= exact * 1.6e-5 + 1.0,
                "√{x}: {got} {exact}"
            );
        }
    }

    #[test]
    fn the_rim_root_is_within_its_bound() {
        // ξ from s (Q28, ξ·33/32) over the rim, where the table's root is
        // under 1/4: within its bound of √(1 − ξ²) (the stepping's own
        // error is the caller's), or refused below 1/64.
        let (q28, q30) = ((1u64 << 28) as f64, Q30);
        let mut refused = 0;
        for i in 0..=100_000 {
            let xi = 0.968 + 0.032 * f64::from(i) / 100_000.0;
            for sign in [1.0, -1.0] {
                let s = (sign * xi * 33.0 / 32.0 * q28) as i32;
                let at = Stepped {
                    d: [0; 3],
                    d_l: 0,
                    s,
                    g: 0,
                    k: 0,
                    root: 0,
                    kappa: 0,
                };
                let xi = f64::from(s) / q28 * 32.0 / 33.0;
                let exact = (1.0 - xi * xi).max(0.0).sqrt();
                match rim_root(&at) {
                    Some(root) => {
                        let got = f64::from(root) / q30;
                        let bound = xi.abs() / exact * 2f64.powi(-29) + 1e-9;
                        assert!((got - exact).abs() <= bound, "ξ = {xi}: {got} {exact}");
                    }
                    None => {
                        assert!(exact < (RIM_ROOT_MIN as f64 + 2.0) / q30, "ξ = {xi}");
                        refused += 1;
                    }
                }
            }
        }
        assert!(refused > 0);
    }
}
