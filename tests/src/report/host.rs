//! Host-side figures of one variant against the f64 reference: the pixel
//! comparison, the frame checksum and the error of `t`.

use crate::compare::{compare_rgb565, near_boundary_map, Comparison};
use crate::reference::{render_reference, sphere_roots, RefFrame, RefScene, Surface};
use crate::report::variant::{frame_checksum, Variant};
use crate::vec3::Vec3;

/// What a primary ray hit, with the table's two checker parities as one
/// surface (they are one plane, so they share `t`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Owner {
    /// The table plane.
    Table,
    /// The sphere with this index in [`RefScene::spheres`].
    Sphere(usize),
}

impl Owner {
    /// The owner of a reference surface; `None` for sky.
    pub fn of(surface: Surface) -> Option<Self> {
        match surface {
            Surface::Sky => None,
            Surface::TableEven | Surface::TableOdd => Some(Owner::Table),
            Surface::Sphere(index) => Some(Owner::Sphere(index)),
        }
    }
}

/// The relative error of the core's `t` against the reference's.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TError {
    /// max |t_core − t_ref| / t_ref over the compared pixels.
    pub max_relative: f64,
    /// The pixel (col, row) where it is largest.
    pub worst: Option<(u32, u32)>,
    /// The same maximum over the compared pixels with no reference
    /// boundary in their 3×3 neighbourhood ([`near_boundary_map`]): away
    /// from silhouettes, where `t` is ill-conditioned.
    pub max_relative_away: f64,
    /// Pixels compared: both hit, and the same surface.
    pub compared: usize,
    /// Pixels where both hit but the core's `t` belongs to another surface
    /// (left out).
    pub other_surface: usize,
    /// Pixels where one hit and the other shows sky (left out).
    pub hit_vs_sky: usize,
}

/// Every host figure of one variant.
#[derive(Clone, Debug, PartialEq)]
pub struct HostFigures {
    /// The variant.
    pub variant: Variant,
    /// The Rgb565 comparison with the reference.
    pub comparison: Comparison,
    /// The error of `t` against the reference of the scene as the core
    /// holds it ([`core_inputs_scene`]): the tracing arithmetic alone.
    pub t_error: TError,
    /// The error of `t` against the reference of the spec's scene: that
    /// plus the rounding of the scene's inputs to `I16F16`.
    pub t_error_spec: TError,
    /// The checksum of the host frame ([`frame_checksum`]).
    pub checksum: u32,
}

/// The surface a core hit at `t` along the primary ray of (`col`, `row`)
/// belongs to: the one whose reference `t` along the same ray is nearest.
///
/// The core tells only `t`, not what it hit; a surface's reference roots
/// are the only places a correct tracer can land, so the nearest one names
/// the surface (at a silhouette, where the core caught the surface behind
/// the reference's, it names that one).
pub fn owner_at(
    scene: &RefScene,
    (col, row): (u32, u32),
    (width, height): (u32, u32),
    t: f64,
) -> Option<Owner> {
    let eye = scene.camera.eye;
    let dir = scene.camera.primary_ray_dir(col, row, width, height);
    let mut candidates = Vec::with_capacity(1 + 2 * scene.spheres.len());
    if let Some(table) = &scene.table {
        if dir.y != 0.0 {
            candidates.push((Owner::Table, (table.height - eye.y) / dir.y));
        }
    }
    for (index, sphere) in scene.spheres.iter().enumerate() {
        if let Some((near, far)) = sphere_roots(eye, dir, sphere.centre, sphere.radius) {
            candidates.push((Owner::Sphere(index), near));
            candidates.push((Owner::Sphere(index), far));
        }
    }
    candidates
        .into_iter()
        .filter(|&(_, root)| root > 0.0)
        .min_by(|a, b| (a.1 - t).abs().total_cmp(&(b.1 - t).abs()))
        .map(|(owner, _)| owner)
}

/// The error of the core's `t` (`core_ts`, row-major as
/// [`Variant::hit_ts`] gives it) against the reference frame of `scene`.
pub fn t_error(scene: &RefScene, reference: &RefFrame, core_ts: &[Option<f64>]) -> TError {
    let (width, height) = (reference.width(), reference.height());
    assert_eq!(core_ts.len(), reference.pixels().len());
    let near_boundary = near_boundary_map(reference);
    let mut error = TError::default();
    for (index, (pixel, &core_t)) in reference.pixels().iter().zip(core_ts).enumerate() {
        let at = (index as u32 % width, index as u32 / width);
        let (ref_t, core_t) = match (pixel.t, core_t) {
            (None, None) => continue,
            (Some(ref_t), Some(core_t)) => (ref_t, core_t),
            _ => {
                error.hit_vs_sky += 1;
                continue;
            }
        };
        if owner_at(scene, at, (width, height), core_t) != Owner::of(pixel.id.surface) {
            error.other_surface += 1;
            continue;
        }
        error.compared += 1;
        let relative = (core_t - ref_t).abs() / ref_t;
        if relative > error.max_relative || error.worst.is_none() {
            error.max_relative = relative;
            error.worst = Some(at);
        }
        if !near_boundary[index] {
            error.max_relative_away = error.max_relative_away.max(relative);
        }
    }
    error
}

/// `RefScene::table()` with its geometry (camera, table, spheres) replaced
/// by the values the core's `scenes::table()` holds: the spec's decimals
/// rounded to `I16F16` (2.2 is 2.199997 there). Only geometry moves `t`;
/// the light and colours stay as the spec writes them.
pub fn core_inputs_scene() -> RefScene {
    let core = fixray::scenes::table();
    let num = |x: fixray::I16F16| x.to_num::<f64>();
    let vec = |v: fixray::Vec3| Vec3::new(num(v.x), num(v.y), num(v.z));
    let mut scene = RefScene::table();
    let camera = core.camera();
    scene.camera.eye = vec(camera.eye);
    scene.camera.target = vec(camera.target);
    scene.camera.up = vec(camera.up);
    scene.camera.fov_y_deg = num(camera.fov_deg);
    if let (Some(table), Some(core_table)) = (scene.table.as_mut(), core.table()) {
        table.height = num(core_table.height);
        table.half_size_x = num(core_table.half_extent);
        table.half_size_z = num(core_table.half_extent);
    }
    assert_eq!(scene.spheres.len(), core.spheres().len());
    for (sphere, core_sphere) in scene.spheres.iter_mut().zip(core.spheres()) {
        sphere.centre = vec(core_sphere.centre);
        sphere.radius = num(core_sphere.radius);
    }
    scene
}

/// The two references a variant is measured against, at one frame size.
#[derive(Clone, Debug)]
pub struct References {
    /// The spec's scene, [`RefScene::table`].
    pub spec: RefScene,
    /// Its reference frame: the pixels are compared with this one.
    pub spec_frame: RefFrame,
    /// The scene with the core's rounded inputs, [`core_inputs_scene`].
    pub core_inputs: RefScene,
    /// Its reference frame.
    pub core_inputs_frame: RefFrame,
}

impl References {
    /// Both references at `width` × `height`.
    pub fn new(width: u32, height: u32) -> Self {
        let spec = RefScene::table();
        let core_inputs = core_inputs_scene();
        Self {
            spec_frame: render_reference(&spec, width, height),
            core_inputs_frame: render_reference(&core_inputs, width, height),
            spec,
            core_inputs,
        }
    }
}

/// Renders `variant` at the references' size and measures it: the pixels
/// against the spec's reference, `t` against both.
pub fn measure(variant: Variant, references: &References) -> HostFigures {
    let (width, height) = (
        references.spec_frame.width(),
        references.spec_frame.height(),
    );
    let frame = variant.render(width, height);
    let ts = variant.hit_ts(width, height);
    HostFigures {
        variant,
        comparison: compare_rgb565(&frame, &references.spec_frame),
        t_error: t_error(&references.core_inputs, &references.core_inputs_frame, &ts),
        t_error_spec: t_error(&references.spec, &references.spec_frame, &ts),
        checksum: frame_checksum(&frame),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reference_against_itself_has_no_t_error() {
        let scene = RefScene::table();
        let reference = render_reference(&scene, 40, 30);
        let ts: Vec<_> = reference.pixels().iter().map(|pixel| pixel.t).collect();
        let error = t_error(&scene, &reference, &ts);
        assert_eq!(error.max_relative, 0.0);
        assert_eq!(error.other_surface + error.hit_vs_sky, 0);
        assert_eq!(error.compared, ts.iter().flatten().count());
        assert!(error.compared > 600);
    }

    #[test]
    fn the_core_inputs_are_the_spec_rounded_to_q16() {
        let scene = core_inputs_scene();
        assert_eq!(scene.camera.eye.y, (2.2f64 * 65536.0).round() / 65536.0);
        assert_eq!(
            scene.spheres[1].centre.x,
            (1.9f64 * 65536.0).round() / 65536.0
        );
        assert_eq!(scene.camera.eye.z, -7.0);
        assert_eq!(scene.to_light, RefScene::table().to_light);
    }

    #[test]
    fn a_t_on_the_surface_behind_is_left_out() {
        let scene = RefScene::table();
        let reference = render_reference(&scene, 40, 30);
        // A pixel on the big sphere (index 0) whose ray goes on to the table.
        let (index, pixel) = reference
            .pixels()
            .iter()
            .enumerate()
            .find(|(index, pixel)| {
                let at = (*index as u32 % 40, *index as u32 / 40);
                let dir = scene.camera.primary_ray_dir(at.0, at.1, 40, 30);
                pixel.id.surface == Surface::Sphere(0) && dir.y < 0.0
            })
            .unwrap();
        let at = (index as u32 % 40, index as u32 / 40);
        let dir = scene.camera.primary_ray_dir(at.0, at.1, 40, 30);
        let table_t = -scene.camera.eye.y / dir.y;
        assert_eq!(owner_at(&scene, at, (40, 30), table_t), Some(Owner::Table));
        let mut ts: Vec<_> = reference.pixels().iter().map(|pixel| pixel.t).collect();
        ts[index] = Some(table_t);
        let error = t_error(&scene, &reference, &ts);
        assert_eq!(error.other_surface, 1);
        assert_eq!(error.max_relative, 0.0);
        // Slightly off on the right surface: counted.
        ts[index] = Some(pixel.t.unwrap() * (1.0 + 1e-6));
        let error = t_error(&scene, &reference, &ts);
        assert_eq!(error.other_surface, 0);
        assert!((error.max_relative - 1e-6).abs() < 1e-12);
        assert_eq!(error.worst, Some(at));
    }
}
