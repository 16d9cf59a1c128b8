//! Standard scenes, shared by the tests, the simulator and the benchmarks.

use crate::model::camera::Camera;
use crate::model::error::SceneError;
use crate::model::light::{Light, Sky};
#[cfg(feature = "materials")]
use crate::model::material::Material;
use crate::model::rgb::Rgb;
use crate::model::scene::Scene;
use crate::model::sphere::Sphere;
use crate::model::table::Table;
use crate::model::vec3::Vec3;
use fixed::types::{I16F16, U1F31};

/// [`TABLE`]'s checkered table: the plane `y = 0`, 20 × 20.
const CHECKER: Table = Table::new(
    I16F16::ZERO,
    I16F16::lit("10"),
    Rgb::lit("0.9", "0.9", "0.9"),
    Rgb::lit("0.2", "0.2", "0.2"),
);

/// [`TABLE`]'s light: up, to the left and toward the eye.
const LIGHT: Light = Light::new(Vec3::lit("-1", "2", "-1.5"), U1F31::lit("0.15"));

/// [`TABLE`]'s sky.
const SKY: Sky = Sky::new(
    Rgb::lit("0.30", "0.50", "0.90"),
    Rgb::lit("0.85", "0.90", "1.00"),
);

const RED: Rgb = Rgb::lit("0.85", "0.20", "0.15");
const BLUE: Rgb = Rgb::lit("0.20", "0.45", "0.85");
const GREEN: Rgb = Rgb::lit("0.30", "0.80", "0.30");
const WHITE: Rgb = Rgb::lit("0.95", "0.95", "0.95");
const GOLD: Rgb = Rgb::lit("0.90", "0.70", "0.20");

/// A camera with world up `(0, 1, 0)`.
const fn camera(eye: Vec3, target: Vec3, fov_deg: &str) -> Camera {
    Camera::new(eye, target, Vec3::lit("0", "1", "0"), I16F16::lit(fov_deg))
}

/// The scene, or a compile-time error for a standard scene out of range.
const fn valid<const N: usize>(scene: Result<Scene<N>, SceneError>) -> Scene<N> {
    match scene {
        Ok(scene) => scene,
        Err(_) => panic!("every standard scene is valid"),
    }
}

/// The standard scene `table`, exactly as specified in the README: three
/// spheres on a 20 × 20 checkered table, seen from `(0, 2.2, −7)`. Its
/// table, light, sky and colours are the gallery's too.
pub const TABLE: Scene<3> = valid(Scene::new(
    camera(
        Vec3::lit("0", "2.2", "-7"),
        Vec3::lit("0", "0.6", "0"),
        "40",
    ),
    Some(CHECKER),
    [
        Sphere::new(Vec3::lit("0", "1", "0"), I16F16::lit("1"), RED),
        Sphere::new(Vec3::lit("1.9", "0.5", "-0.8"), I16F16::lit("0.5"), BLUE),
        Sphere::new(Vec3::lit("-1.7", "0.6", "0.9"), I16F16::lit("0.6"), GREEN),
    ],
    LIGHT,
    SKY,
));

/// The standard scene `table` (a copy of [`TABLE`]).
///
/// ```
/// let scene = fixray::scenes::table();
/// assert_eq!(scene.spheres().len(), 3);
/// ```
pub const fn table() -> Scene<3> {
    TABLE
}

/// `snowman`: three spheres stacked into each other, and a nose that
/// sinks into the head: intersecting spheres.
pub const SNOWMAN: Scene<4> = valid(Scene::new(
    camera(
        Vec3::lit("1.5", "2.4", "-6.5"),
        Vec3::lit("0", "1.5", "0"),
        "40",
    ),
    Some(CHECKER),
    [
        Sphere::new(Vec3::lit("0", "0.9", "0"), I16F16::lit("0.9"), WHITE),
        Sphere::new(Vec3::lit("0", "2.05", "0"), I16F16::lit("0.6"), WHITE),
        Sphere::new(Vec3::lit("0", "2.85", "0"), I16F16::lit("0.38"), WHITE),
        Sphere::new(Vec3::lit("0.05", "2.85", "-0.4"), I16F16::lit("0.07"), GOLD),
    ],
    LIGHT,
    SKY,
));

/// `shadow-row`: five balls in a row under a low light from the side,
/// each shading the next: spheres shadowing spheres.
pub const SHADOW_ROW: Scene<5> = valid(Scene::new(
    camera(
        Vec3::lit("0", "2.5", "-8"),
        Vec3::lit("0", "0.5", "0"),
        "40",
    ),
    Some(CHECKER),
    [
        Sphere::new(Vec3::lit("-3", "0.6", "0"), I16F16::lit("0.6"), RED),
        Sphere::new(Vec3::lit("-1.5", "0.6", "0"), I16F16::lit("0.6"), BLUE),
        Sphere::new(Vec3::lit("0", "0.6", "0"), I16F16::lit("0.6"), GREEN),
        Sphere::new(Vec3::lit("1.5", "0.6", "0"), I16F16::lit("0.6"), GOLD),
        Sphere::new(Vec3::lit("3", "0.6", "0"), I16F16::lit("0.6"), WHITE),
    ],
    Light::new(Vec3::lit("-2", "0.7", "-0.3"), U1F31::lit("0.15")),
    SKY,
));

/// `sunk`: a ball sunk to its equator in the table, beside one resting
/// on it: a sphere crossing the table plane.
pub const SUNK: Scene<2> = valid(Scene::new(
    camera(
        Vec3::lit("0", "2.2", "-7"),
        Vec3::lit("0", "0.4", "0"),
        "40",
    ),
    Some(CHECKER),
    [
        Sphere::new(Vec3::lit("-0.6", "0", "0"), I16F16::lit("1.3"), RED),
        Sphere::new(Vec3::lit("1.8", "0.5", "-1"), I16F16::lit("0.5"), BLUE),
    ],
    LIGHT,
    SKY,
));

/// `stacked`: a small ball resting on a big one (they touch), which it
/// shades.
pub const STACKED: Scene<2> = valid(Scene::new(
    camera(
        Vec3::lit("0", "2.4", "-7"),
        Vec3::lit("0", "1.4", "0"),
        "40",
    ),
    Some(CHECKER),
    [
        Sphere::new(Vec3::lit("0", "1.2", "0"), I16F16::lit("1.2"), BLUE),
        Sphere::new(Vec3::lit("0", "2.8", "0"), I16F16::lit("0.4"), GOLD),
    ],
    LIGHT,
    SKY,
));

/// `wide-lens`: [`TABLE`]'s spheres through a 90° lens, from closer.
pub const WIDE_LENS: Scene<3> = valid(Scene::new(
    camera(
        Vec3::lit("0", "1.8", "-3.5"),
        Vec3::lit("0", "0.6", "0"),
        "90",
    ),
    Some(CHECKER),
    *TABLE.spheres(),
    LIGHT,
    SKY,
));

/// `floating`: three spheres in the sky, no table.
pub const FLOATING: Scene<3> = valid(Scene::new(
    camera(
        Vec3::lit("0", "0.5", "-6"),
        Vec3::lit("0", "0.5", "0"),
        "40",
    ),
    None,
    [
        Sphere::new(Vec3::lit("0", "0.5", "0"), I16F16::lit("1"), RED),
        Sphere::new(Vec3::lit("1.9", "1.4", "0.6"), I16F16::lit("0.5"), BLUE),
        Sphere::new(Vec3::lit("-1.8", "-0.4", "0.4"), I16F16::lit("0.6"), GREEN),
    ],
    LIGHT,
    SKY,
));

/// `grazing`: [`TABLE`]'s spheres from a camera just above the table,
/// whose checker lines crowd toward the horizon.
pub const GRAZING: Scene<3> = valid(Scene::new(
    camera(
        Vec3::lit("0.5", "0.15", "-8"),
        Vec3::lit("0", "0.5", "0"),
        "35",
    ),
    Some(CHECKER),
    *TABLE.spheres(),
    LIGHT,
    SKY,
));

/// `top-down`: [`TABLE`] seen from straight above (world up along +z).
pub const TOP_DOWN: Scene<3> = valid(Scene::new(
    Camera::new(
        Vec3::lit("0", "12", "0"),
        Vec3::lit("0", "0", "0"),
        Vec3::lit("0", "0", "1"),
        I16F16::lit("45"),
    ),
    Some(CHECKER),
    *TABLE.spheres(),
    LIGHT,
    SKY,
));

/// `close-up`: [`TABLE`]'s red sphere filling the frame.
pub const CLOSE_UP: Scene<3> = valid(Scene::new(
    camera(
        Vec3::lit("0.3", "1.4", "-2.4"),
        Vec3::lit("0", "1", "0"),
        "40",
    ),
    Some(CHECKER),
    *TABLE.spheres(),
    LIGHT,
    SKY,
));

/// `dozen`: twelve small balls on the table, in three rows of four.
pub const DOZEN: Scene<12> = valid(Scene::new(
    camera(
        Vec3::lit("0", "3", "-8"),
        Vec3::lit("0", "0.3", "0.5"),
        "40",
    ),
    Some(CHECKER),
    [
        Sphere::new(Vec3::lit("-2.4", "0.35", "-1"), I16F16::lit("0.35"), RED),
        Sphere::new(Vec3::lit("-0.8", "0.35", "-1"), I16F16::lit("0.35"), BLUE),
        Sphere::new(Vec3::lit("0.8", "0.35", "-1"), I16F16::lit("0.35"), GREEN),
        Sphere::new(Vec3::lit("2.4", "0.35", "-1"), I16F16::lit("0.35"), GOLD),
        Sphere::new(Vec3::lit("-2.4", "0.35", "0.5"), I16F16::lit("0.35"), GOLD),
        Sphere::new(Vec3::lit("-0.8", "0.35", "0.5"), I16F16::lit("0.35"), RED),
        Sphere::new(Vec3::lit("0.8", "0.35", "0.5"), I16F16::lit("0.35"), BLUE),
        Sphere::new(Vec3::lit("2.4", "0.35", "0.5"), I16F16::lit("0.35"), GREEN),
        Sphere::new(Vec3::lit("-2.4", "0.35", "2"), I16F16::lit("0.35"), GREEN),
        Sphere::new(Vec3::lit("-0.8", "0.35", "2"), I16F16::lit("0.35"), GOLD),
        Sphere::new(Vec3::lit("0.8", "0.35", "2"), I16F16::lit("0.35"), RED),
        Sphere::new(Vec3::lit("2.4", "0.35", "2"), I16F16::lit("0.35"), BLUE),
    ],
    LIGHT,
    SKY,
));

/// `beside`: a sphere level with the eye, half behind it, at the frame's
/// edge: a sphere straddling the plane of the eye.
pub const BESIDE: Scene<3> = valid(Scene::new(
    camera(
        Vec3::lit("0", "1.5", "-5"),
        Vec3::lit("0", "0.8", "0"),
        "50",
    ),
    Some(CHECKER),
    [
        Sphere::new(Vec3::lit("0", "1", "0"), I16F16::lit("1"), RED),
        Sphere::new(Vec3::lit("2.1", "1.2", "-5"), I16F16::lit("1.2"), GREEN),
        Sphere::new(Vec3::lit("-1.7", "0.5", "-1"), I16F16::lit("0.5"), BLUE),
    ],
    LIGHT,
    SKY,
));

/// `chrome` (feature `materials`): a chrome ball with a highlight, a gold
/// mirror and a plain red ball on the checkered table.
#[cfg(feature = "materials")]
pub const CHROME: Scene<3> = valid(Scene::new(
    *TABLE.camera(),
    Some(CHECKER),
    [
        Sphere::new(
            Vec3::lit("0", "1", "0"),
            I16F16::lit("1"),
            Rgb::lit("0.15", "0.15", "0.15"),
        )
        .with_material(Material::new(U1F31::lit("0.7"), 60, U1F31::lit("0.8"))),
        Sphere::new(Vec3::lit("1.9", "0.5", "-0.8"), I16F16::lit("0.5"), RED),
        Sphere::new(Vec3::lit("-1.7", "0.6", "0.9"), I16F16::lit("0.6"), GOLD)
            .with_material(Material::new(U1F31::ZERO, 1, U1F31::lit("0.5"))),
    ],
    LIGHT,
    SKY,
));

/// `glossy-table` (feature `materials`): [`TABLE`]'s spheres, the red one
/// with a highlight, on a table that reflects them.
#[cfg(feature = "materials")]
pub const GLOSSY_TABLE: Scene<3> =
    valid(Scene::new(
        *TABLE.camera(),
        Some(CHECKER.with_material(Material::new(U1F31::ZERO, 1, U1F31::lit("0.35")))),
        [
            Sphere::new(Vec3::lit("0", "1", "0"), I16F16::lit("1"), RED)
                .with_material(Material::new(U1F31::lit("0.5"), 30, U1F31::ZERO)),
            Sphere::new(Vec3::lit("1.9", "0.5", "-0.8"), I16F16::lit("0.5"), BLUE),
            Sphere::new(Vec3::lit("-1.7", "0.6", "0.9"), I16F16::lit("0.6"), GREEN),
        ],
        LIGHT,
        SKY,
    ));

/// `highlights` (feature `materials`): [`TABLE`] with a highlight on each
/// sphere (exponents 12, 30 and 80) and no mirror.
#[cfg(feature = "materials")]
pub const HIGHLIGHTS: Scene<3> =
    valid(Scene::new(
        *TABLE.camera(),
        Some(CHECKER),
        [
            Sphere::new(Vec3::lit("0", "1", "0"), I16F16::lit("1"), RED)
                .with_material(Material::new(U1F31::lit("0.5"), 30, U1F31::ZERO)),
            Sphere::new(Vec3::lit("1.9", "0.5", "-0.8"), I16F16::lit("0.5"), BLUE)
                .with_material(Material::new(U1F31::lit("0.8"), 80, U1F31::ZERO)),
            Sphere::new(Vec3::lit("-1.7", "0.6", "0.9"), I16F16::lit("0.6"), GREEN)
                .with_material(Material::new(U1F31::lit("0.3"), 12, U1F31::ZERO)),
        ],
        LIGHT,
        SKY,
    ));

/// The gallery: every named scene, for the simulator (`--scene NAME`), the
/// accuracy tests and the benchmarks. Each entry's scene has its own
/// sphere count, so a scene is reached through [`Gallery::visit`].
///
/// ```
/// use fixray::scenes::{Gallery, Visit};
/// struct Count;
/// impl Visit for Count {
///     type Output = usize;
///     fn scene<const N: usize>(self, _: &fixray::Scene<N>) -> usize {
///         N
///     }
/// }
/// assert_eq!(Gallery::from_name("snowman").map(|g| g.visit(Count)), Some(4));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Gallery {
    /// [`TABLE`].
    Table,
    /// [`SNOWMAN`].
    Snowman,
    /// [`SHADOW_ROW`].
    ShadowRow,
    /// [`SUNK`].
    Sunk,
    /// [`STACKED`].
    Stacked,
    /// [`WIDE_LENS`].
    WideLens,
    /// [`FLOATING`].
    Floating,
    /// [`GRAZING`].
    Grazing,
    /// [`TOP_DOWN`].
    TopDown,
    /// [`CLOSE_UP`].
    CloseUp,
    /// [`DOZEN`].
    Dozen,
    /// [`BESIDE`].
    Beside,
    /// [`CHROME`].
    #[cfg(feature = "materials")]
    Chrome,
    /// [`GLOSSY_TABLE`].
    #[cfg(feature = "materials")]
    GlossyTable,
    /// [`HIGHLIGHTS`].
    #[cfg(feature = "materials")]
    Highlights,
}

/// How many scenes the gallery has: 12, and 3 more with feature
/// `materials`.
#[cfg(not(feature = "materials"))]
pub const GALLERY_LEN: usize = 12;
/// How many scenes the gallery has: 12, and 3 more with feature
/// `materials`.
#[cfg(feature = "materials")]
pub const GALLERY_LEN: usize = 15;

/// What to do with a gallery scene, whatever its sphere count.
pub trait Visit {
    /// What the visit gives.
    type Output;
    /// Does it with `scene`.
    fn scene<const N: usize>(self, scene: &Scene<N>) -> Self::Output;
}

impl Gallery {
    /// Every entry, [`Gallery::Table`] first.
    pub const ALL: [Gallery; GALLERY_LEN] = [
        Gallery::Table,
        Gallery::Snowman,
        Gallery::ShadowRow,
        Gallery::Sunk,
        Gallery::Stacked,
        Gallery::WideLens,
        Gallery::Floating,
        Gallery::Grazing,
        Gallery::TopDown,
        Gallery::CloseUp,
        Gallery::Dozen,
        Gallery::Beside,
        #[cfg(feature = "materials")]
        Gallery::Chrome,
        #[cfg(feature = "materials")]
        Gallery::GlossyTable,
        #[cfg(feature = "materials")]
        Gallery::Highlights,
    ];

    /// The entry's name, lower case with hyphens (`shadow-row`).
    pub const fn name(self) -> &'static str {
        match self {
            Gallery::Table => "table",
            Gallery::Snowman => "snowman",
            Gallery::ShadowRow => "shadow-row",
            Gallery::Sunk => "sunk",
            Gallery::Stacked => "stacked",
            Gallery::WideLens => "wide-lens",
            Gallery::Floating => "floating",
            Gallery::Grazing => "grazing",
            Gallery::TopDown => "top-down",
            Gallery::CloseUp => "close-up",
            Gallery::Dozen => "dozen",
            Gallery::Beside => "beside",
            #[cfg(feature = "materials")]
            Gallery::Chrome => "chrome",
            #[cfg(feature = "materials")]
            Gallery::GlossyTable => "glossy-table",
            #[cfg(feature = "materials")]
            Gallery::Highlights => "highlights",
        }
    }

    /// One line on what the scene shows and what it tests.
    pub const fn about(self) -> &'static str {
        match self {
            Gallery::Table => "three spheres on a checkered table (the standard scene)",
            Gallery::Snowman => "three stacked spheres and a nose, intersecting",
            Gallery::ShadowRow => "five balls in a row, each shading the next",
            Gallery::Sunk => "a ball sunk to its equator in the table",
            Gallery::Stacked => "a small ball resting on a big one",
            Gallery::WideLens => "the table through a 90° lens",
            Gallery::Floating => "three spheres in the sky, no table",
            Gallery::Grazing => "a camera just above the table",
            Gallery::TopDown => "the table from straight above",
            Gallery::CloseUp => "one sphere filling the frame",
            Gallery::Dozen => "twelve small balls on the table",
            Gallery::Beside => "a sphere level with the eye, half behind it",
            #[cfg(feature = "materials")]
            Gallery::Chrome => "mirror balls, one with a highlight, on the table",
            #[cfg(feature = "materials")]
            Gallery::GlossyTable => "a table that reflects the spheres",
            #[cfg(feature = "materials")]
            Gallery::Highlights => "the table's spheres with highlights, no mirror",
        }
    }

    /// The entry named `name` ([`Gallery::name`]).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|entry| entry.name() == name)
    }

    /// Calls `visit` with the entry's scene.
    pub fn visit<V: Visit>(self, visit: V) -> V::Output {
        match self {
            Gallery::Table => visit.scene(&TABLE),
            Gallery::Snowman => visit.scene(&SNOWMAN),
            Gallery::ShadowRow => visit.scene(&SHADOW_ROW),
            Gallery::Sunk => visit.scene(&SUNK),
            Gallery::Stacked => visit.scene(&STACKED),
            Gallery::WideLens => visit.scene(&WIDE_LENS),
            Gallery::Floating => visit.scene(&FLOATING),
            Gallery::Grazing => visit.scene(&GRAZING),
            Gallery::TopDown => visit.scene(&TOP_DOWN),
            Gallery::CloseUp => visit.scene(&CLOSE_UP),
            Gallery::Dozen => visit.scene(&DOZEN),
            Gallery::Beside => visit.scene(&BESIDE),
            #[cfg(feature = "materials")]
            Gallery::Chrome => visit.scene(&CHROME),
            #[cfg(feature = "materials")]
            Gallery::GlossyTable => visit.scene(&GLOSSY_TABLE),
            #[cfg(feature = "materials")]
            Gallery::Highlights => visit.scene(&HIGHLIGHTS),
        }
    }
}
