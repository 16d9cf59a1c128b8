//! Holds every gallery scene (`fixray::scenes::Gallery`) to the f64
//! reference, with the same bar as `accuracy.rs`: at least 99.5 % of the
//! pixels exactly equal in Rgb565, and none more than one step off away
//! from a reference boundary.
//!
//! Run with `cargo test -p fixray-tests --test gallery -- --nocapture` to
//! see the figures, and which scenes the scanline path covers today.

use fixray::scenes::{Gallery, Visit};
use fixray_tests::report::gallery::measure;
use fixray_tests::{ref_scene, render_reference, RefMaterial, Surface};

/// Draws `entry` with the default renderer and its f64 reference at
/// `width` × `height` (the report's [`measure`]) and holds it to the bar.
fn check(entry: Gallery, (width, height): (u32, u32)) {
    let figures = measure(entry, (width, height));
    let label = format!(
        "{} {width}x{height} ({} path, {} pixels traced)",
        entry.name(),
        if figures.fast {
            "scanline"
        } else {
            "per-pixel"
        },
        figures.traced_per_pixel
    );
    println!("{label}\n{}", figures.comparison);
    figures.comparison.assert_holds_bar(&label);
}

#[test]
fn every_gallery_scene_holds_the_bar_at_96x96() {
    for entry in Gallery::ALL {
        check(entry, (96, 96));
    }
}

#[test]
fn every_gallery_scene_holds_the_bar_on_a_wide_panel() {
    // 160×80: aspect 2, so the lens is wider across than up.
    for entry in Gallery::ALL {
        check(entry, (160, 80));
    }
}

#[test]
fn names_are_unique_and_round_trip() {
    for (k, entry) in Gallery::ALL.into_iter().enumerate() {
        assert_eq!(Gallery::from_name(entry.name()), Some(entry));
        assert!(!entry.about().is_empty());
        assert!(
            Gallery::ALL[..k]
                .iter()
                .all(|other| other.name() != entry.name()),
            "{} twice",
            entry.name()
        );
    }
    assert_eq!(Gallery::ALL[0], Gallery::Table);
    assert_eq!(Gallery::from_name("teapot"), None);
}

/// What the stepped forms decide, scene by scene at 240×240: spheres that
/// shade one another, meet or cross the table are tested from the stepped
/// normal, a wide lens is checked per run, a sphere across the eye's plane
/// is traced only where it shows (`beside`'s is out of the frame): no
/// gallery scene traces more than a few pixels, besides the surfaces with
/// a highlight or a mirror, which are traced with their bounce.
#[test]
fn pixels_are_traced_only_where_the_forms_cannot_decide() {
    use fixray_tests::report::gallery::render;
    let (width, height) = (240, 240);
    let frame = u64::from(width * height);
    for entry in Gallery::ALL {
        let host = render(entry, (width, height));
        assert!(host.fast, "{}", entry.name());
        // `floating` traces a few rim pixels whose state leaves the fast
        // formats.
        let traced = host.traced_per_pixel();
        let finished = entry.visit(Finished((width, height)));
        // A traced sphere's columns are its padded span's, one pixel
        // beyond its silhouette each side of each row (`SphereRow`).
        let margin = frame / 1000 + 2 * u64::from(height) * finished.1;
        assert!(
            traced <= finished.0 + margin,
            "{}: {traced} traced, {} for materials",
            entry.name(),
            finished.0
        );
    }
}

/// How many pixels the renderer traces for materials at most, by the
/// reference frame: those that show a surface with a material that is not
/// plain, or, where the table has one, every pixel of a row that shows the
/// table (such rows are traced whole); and how many spheres have one.
struct Finished((u32, u32));

impl Visit for Finished {
    type Output = (u64, u64);

    fn scene<const N: usize>(self, scene: &fixray::Scene<N>) -> (u64, u64) {
        let (width, height) = self.0;
        let reference = ref_scene(scene);
        let frame = render_reference(&reference, width, height);
        let table_finished = scene.table().is_some_and(|t| !t.material.is_plain());
        let mut allowed = 0;
        for row in 0..height {
            let ids = (0..width).map(|col| frame.get(col, row).id.surface);
            let shows_table = ids
                .clone()
                .any(|surface| matches!(surface, Surface::TableEven | Surface::TableOdd));
            allowed += if table_finished && shows_table {
                u64::from(width)
            } else {
                ids.filter(|&surface| reference.material(surface) != RefMaterial::PLAIN)
                    .count() as u64
            };
        }
        let spheres = scene.spheres().iter().filter(|s| !s.material.is_plain());
        (allowed, spheres.count() as u64)
    }
}
