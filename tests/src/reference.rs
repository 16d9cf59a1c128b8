//! The f64 reference raytracer, written straight from the spec of the
//! standard scene `table` and sharing no code with the core.
//!
//! Everything here is textbook f64: `sqrt` and `tan` from std, no epsilons,
//! no fixed point. Where the spec leaves a choice open, the choice is
//! documented on the item that makes it.

use embedded_graphics::pixelcolor::{Rgb565, Rgb888};

use crate::vec3::Vec3;

/// A pinhole camera as the spec describes it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefCamera {
    /// Eye position.
    pub eye: Vec3,
    /// The point the camera looks at.
    pub target: Vec3,
    /// World up, used to build the basis.
    pub up: Vec3,
    /// Vertical field of view, in degrees.
    pub fov_y_deg: f64,
}

impl RefCamera {
    /// Direction (not unit length) of the primary ray through the centre of
    /// pixel (`col`, `row`) of a `width` × `height` frame; `row` 0 is the top.
    pub fn primary_ray_dir(&self, col: u32, row: u32, width: u32, height: u32) -> Vec3 {
        let forward = (self.target - self.eye).normalized();
        let right = self.up.cross(forward).normalized();
        let up = forward.cross(right);
        let half_height = (self.fov_y_deg.to_radians() / 2.0).tan();
        let aspect = f64::from(width) / f64::from(height);
        let screen_x = (f64::from(col) + 0.5) / f64::from(width) * 2.0 - 1.0;
        let screen_y = 1.0 - (f64::from(row) + 0.5) / f64::from(height) * 2.0;
        forward + right * (screen_x * half_height * aspect) + up * (screen_y * half_height)
    }
}

/// The table: the plane y = `height` (0 in the standard scene), drawn where
/// |x| ≤ `half_size_x` and |z| ≤ `half_size_z`, checkered in unit squares.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefTable {
    /// The plane's height y.
    pub height: f64,
    /// Half the table's extent along x.
    pub half_size_x: f64,
    /// Half the table's extent along z.
    pub half_size_z: f64,
    /// Albedo where floor(x) + floor(z) is even.
    pub even_albedo: Vec3,
    /// Albedo where floor(x) + floor(z) is odd.
    pub odd_albedo: Vec3,
    /// Its highlight and mirror.
    pub material: RefMaterial,
}

/// A surface's highlight and mirror, as the spec defines them (see
/// [`RefScene::shade_local`] and [`RefScene::trace_pixel`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefMaterial {
    /// The highlight's strength k_s.
    pub specular: f64,
    /// The highlight's exponent p.
    pub shininess: i32,
    /// The mirror's reflectance k_r.
    pub mirror: f64,
}

impl RefMaterial {
    /// No highlight, no mirror.
    pub const PLAIN: Self = Self {
        specular: 0.0,
        shininess: 1,
        mirror: 0.0,
    };
}

/// A sphere.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefSphere {
    /// Centre.
    pub centre: Vec3,
    /// Radius.
    pub radius: f64,
    /// Albedo (linear RGB, 0..1).
    pub albedo: Vec3,
    /// Its highlight and mirror.
    pub material: RefMaterial,
}

/// The sky's vertical gradient, by frame row.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefSky {
    /// Colour of the top row.
    pub zenith: Vec3,
    /// Colour of the bottom row.
    pub horizon: Vec3,
}

/// A whole scene in f64.
#[derive(Clone, Debug, PartialEq)]
pub struct RefScene {
    /// The camera.
    pub camera: RefCamera,
    /// The table, if the scene has one.
    pub table: Option<RefTable>,
    /// The spheres; a pixel's id names them by index into this list.
    pub spheres: Vec<RefSphere>,
    /// Unit vector from a surface point toward the (directional) light.
    pub to_light: Vec3,
    /// Ambient term k_a.
    pub ambient: f64,
    /// Background.
    pub sky: RefSky,
}

impl RefScene {
    /// The standard scene `table`, every number as the spec writes it.
    pub fn table() -> Self {
        Self {
            camera: RefCamera {
                eye: Vec3::new(0.0, 2.2, -7.0),
                target: Vec3::new(0.0, 0.6, 0.0),
                up: Vec3::new(0.0, 1.0, 0.0),
                fov_y_deg: 40.0,
            },
            table: Some(RefTable {
                height: 0.0,
                half_size_x: 10.0,
                half_size_z: 10.0,
                even_albedo: Vec3::new(0.9, 0.9, 0.9),
                odd_albedo: Vec3::new(0.2, 0.2, 0.2),
                material: RefMaterial::PLAIN,
            }),
            spheres: vec![
                RefSphere {
                    centre: Vec3::new(0.0, 1.0, 0.0),
                    radius: 1.0,
                    albedo: Vec3::new(0.85, 0.20, 0.15),
                    material: RefMaterial::PLAIN,
                },
                RefSphere {
                    centre: Vec3::new(1.9, 0.5, -0.8),
                    radius: 0.5,
                    albedo: Vec3::new(0.20, 0.45, 0.85),
                    material: RefMaterial::PLAIN,
                },
                RefSphere {
                    centre: Vec3::new(-1.7, 0.6, 0.9),
                    radius: 0.6,
                    albedo: Vec3::new(0.30, 0.80, 0.30),
                    material: RefMaterial::PLAIN,
                },
            ],
            to_light: Vec3::new(-1.0, 2.0, -1.5).normalized(),
            ambient: 0.15,
            sky: RefSky {
                zenith: Vec3::new(0.30, 0.50, 0.90),
                horizon: Vec3::new(0.85, 0.90, 1.00),
            },
        }
    }
}

/// What a pixel shows, without the shadow flag.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Surface {
    /// Nothing was hit.
    Sky,
    /// A table square with floor(x) + floor(z) even.
    TableEven,
    /// A table square with floor(x) + floor(z) odd.
    TableOdd,
    /// The sphere with this index in [`RefScene::spheres`].
    Sphere(usize),
}

/// What a pixel shows: the surface and whether it lies in another object's
/// shadow. Two neighbouring pixels with different ids sit on a colour
/// discontinuity of the image.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PixelId {
    /// The surface hit.
    pub surface: Surface,
    /// True when s = 0 changed the colour: the light is blocked *and* the
    /// surface faces it (n·L > 0). Where n·L ≤ 0, s multiplies zero, so it is
    /// not tested and this stays false; the shadow edge then carries no
    /// colour step and must not count as a boundary.
    pub shadowed: bool,
    /// On a mirror (k_r > 0): what its reflected ray shows, the surface and
    /// its shadow flag, so that an edge seen in the reflection is a
    /// boundary too. `None` elsewhere.
    pub reflected: Option<(Surface, bool)>,
}

/// The nearest intersection of a ray with the scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Ray parameter: the hit point is origin + t·dir.
    pub t: f64,
    /// The hit point.
    pub point: Vec3,
    /// Unit outward normal at the hit point.
    pub normal: Vec3,
    /// Albedo at the hit point.
    pub albedo: Vec3,
    /// The surface hit.
    pub surface: Surface,
}

/// The two roots t_near ≤ t_far of |origin + t·dir − centre|² = radius², or
/// `None` when the ray's line misses the sphere (negative discriminant).
/// `dir` need not be unit length.
pub fn sphere_roots(origin: Vec3, dir: Vec3, centre: Vec3, radius: f64) -> Option<(f64, f64)> {
    let oc = origin - centre;
    let a = dir.dot(dir);
    let b = dir.dot(oc);
    let c = oc.dot(oc) - radius * radius;
    let discriminant = b * b - a * c;
    if discriminant < 0.0 {
        return None;
    }
    let root = discriminant.sqrt();
    Some(((-b - root) / a, (-b + root) / a))
}

/// Parameter t > 0 where the ray meets the plane y = `height`, if it does.
fn table_plane_t(origin: Vec3, dir: Vec3, height: f64) -> Option<f64> {
    if dir.y == 0.0 {
        return None;
    }
    let t = -(origin.y - height) / dir.y;
    (t > 0.0).then_some(t)
}

/// True when floor(x) + floor(z) is even.
pub fn checker_is_even(x: f64, z: f64) -> bool {
    // Float sum then rem_euclid: exact for the integers that can occur here
    // (|x|, |z| ≤ 10) and correct for negative sums.
    (x.floor() + z.floor()).rem_euclid(2.0) == 0.0
}

impl RefScene {
    /// The nearest hit with t > 0 (strictly) of the ray origin + t·dir.
    pub fn nearest_hit(&self, origin: Vec3, dir: Vec3) -> Option<Hit> {
        self.nearest_hit_but(origin, dir, |_| false)
    }

    /// [`RefScene::nearest_hit`] of the surfaces for which `skip` is false.
    fn nearest_hit_but(
        &self,
        origin: Vec3,
        dir: Vec3,
        skip: impl Fn(Surface) -> bool,
    ) -> Option<Hit> {
        let mut nearest: Option<Hit> = None;
        let mut keep_if_nearer = |hit: Hit| {
            if !skip(hit.surface) && nearest.is_none_or(|best| hit.t < best.t) {
                nearest = Some(hit);
            }
        };

        if let Some(table) = &self.table {
            if let Some(t) = table_plane_t(origin, dir, table.height) {
                let point = origin + dir * t;
                if point.x.abs() <= table.half_size_x && point.z.abs() <= table.half_size_z {
                    let even = checker_is_even(point.x, point.z);
                    keep_if_nearer(Hit {
                        t,
                        point,
                        normal: Vec3::new(0.0, 1.0, 0.0),
                        albedo: if even {
                            table.even_albedo
                        } else {
                            table.odd_albedo
                        },
                        surface: if even {
                            Surface::TableEven
                        } else {
                            Surface::TableOdd
                        },
                    });
                }
            }
        }

        for (index, sphere) in self.spheres.iter().enumerate() {
            let Some((t_near, t_far)) = sphere_roots(origin, dir, sphere.centre, sphere.radius)
            else {
                continue;
            };
            // The nearer root unless it is behind (or at) the origin.
            let t = if t_near > 0.0 { t_near } else { t_far };
            if t <= 0.0 {
                continue;
            }
            let point = origin + dir * t;
            keep_if_nearer(Hit {
                t,
                point,
                normal: (point - sphere.centre) * (1.0 / sphere.radius),
                albedo: sphere.albedo,
                surface: Surface::Sphere(index),
            });
        }
        nearest
    }

    /// True when the ray from `point` toward the light meets, at some t > 0,
    /// a sphere other than `hit_surface` (for a table point: any sphere).
    /// The table never casts a shadow.
    pub fn light_blocked(&self, point: Vec3, hit_surface: Surface) -> bool {
        self.spheres.iter().enumerate().any(|(index, sphere)| {
            if hit_surface == Surface::Sphere(index) {
                return false;
            }
            sphere_roots(point, self.to_light, sphere.centre, sphere.radius)
                .is_some_and(|(t_near, t_far)| t_near > 0.0 || t_far > 0.0)
        })
    }

    /// Linear colour of a hit (before clamping) and whether it is shadowed
    /// in the sense of [`PixelId::shadowed`].
    pub fn shade(&self, hit: &Hit) -> (Vec3, bool) {
        let facing = hit.normal.dot(self.to_light).max(0.0);
        let shadowed = facing > 0.0 && self.light_blocked(hit.point, hit.surface);
        let s = if shadowed { 0.0 } else { 1.0 };
        let intensity = self.ambient + (1.0 - self.ambient) * facing * s;
        (hit.albedo * intensity, shadowed)
    }

    /// The material of `surface` (plain for the sky).
    pub fn material(&self, surface: Surface) -> RefMaterial {
        match surface {
            Surface::Sky => RefMaterial::PLAIN,
            Surface::TableEven | Surface::TableOdd => self
                .table
                .as_ref()
                .map_or(RefMaterial::PLAIN, |table| table.material),
            Surface::Sphere(index) => self.spheres[index].material,
        }
    }

    /// The spec's local colour of a hit seen along `dir`: the diffuse term
    /// of [`RefScene::shade`], and the highlight k_s·s·max(0, R·V)^p with
    /// R = 2(n·L)n − L, V = −dir/|dir|, zero where n·L ≤ 0. Also whether
    /// it is shadowed, as [`RefScene::shade`] says.
    pub fn shade_local(&self, hit: &Hit, dir: Vec3) -> (Vec3, f64, bool) {
        let (diffuse, shadowed) = self.shade(hit);
        let material = self.material(hit.surface);
        let n_dot_l = hit.normal.dot(self.to_light);
        let mut highlight = 0.0;
        if material.specular > 0.0 && n_dot_l > 0.0 && !shadowed {
            let reflected = hit.normal * (2.0 * n_dot_l) - self.to_light;
            let view = dir * (-1.0 / dir.dot(dir).sqrt());
            highlight = material.specular * reflected.dot(view).max(0.0).powi(material.shininess);
        }
        (diffuse, highlight, shadowed)
    }

    /// The nearest hit with t > 0 along origin + t·dir of any surface but
    /// `leaving` (a reflected ray never meets the mirror it leaves: a
    /// sphere's goes outward, and a plane is met once).
    pub fn nearest_hit_leaving(&self, origin: Vec3, dir: Vec3, leaving: Surface) -> Option<Hit> {
        let from_table = matches!(leaving, Surface::TableEven | Surface::TableOdd);
        self.nearest_hit_but(origin, dir, |surface| match surface {
            Surface::TableEven | Surface::TableOdd => from_table,
            other => other == leaving,
        })
    }

    /// The sky seen along `dir`: horizon + (zenith − horizon)·max(0, ŷ).
    pub fn sky_along(&self, dir: Vec3) -> Vec3 {
        let up = (dir.y / dir.dot(dir).sqrt()).clamp(0.0, 1.0);
        self.sky.horizon + (self.sky.zenith - self.sky.horizon) * up
    }

    /// Sky colour of frame row `row` of `height` rows. A one-row frame shows
    /// the zenith (the spec's j/(H−1) is 0/0 there).
    pub fn sky_colour(&self, row: u32, height: u32) -> Vec3 {
        let fraction = if height > 1 {
            f64::from(row) / f64::from(height - 1)
        } else {
            0.0
        };
        self.sky.zenith + (self.sky.horizon - self.sky.zenith) * fraction
    }

    /// Everything about pixel (`col`, `row`) of a `width` × `height` frame.
    pub fn trace_pixel(&self, col: u32, row: u32, width: u32, height: u32) -> RefPixel {
        let dir = self.camera.primary_ray_dir(col, row, width, height);
        match self.nearest_hit(self.camera.eye, dir) {
            Some(hit) => {
                let (diffuse, highlight, shadowed) = self.shade_local(&hit, dir);
                let material = self.material(hit.surface);
                let white = |h: f64| Vec3::new(h, h, h);
                let mut colour = diffuse + white(highlight);
                let mut reflected = None;
                if material.mirror > 0.0 {
                    // One bounce: D − 2(D·n)n, shaded locally where it lands.
                    let bounce = dir - hit.normal * (2.0 * dir.dot(hit.normal));
                    let (seen, id) = match self.nearest_hit_leaving(hit.point, bounce, hit.surface)
                    {
                        Some(far) => {
                            let (seen, glint, shadowed) = self.shade_local(&far, bounce);
                            let seen = seen + white(glint);
                            let clamped =
                                Vec3::new(seen.x.min(1.0), seen.y.min(1.0), seen.z.min(1.0));
                            (clamped, (far.surface, shadowed))
                        }
                        None => (self.sky_along(bounce), (Surface::Sky, false)),
                    };
                    colour = diffuse * (1.0 - material.mirror)
                        + white(highlight)
                        + seen * material.mirror;
                    reflected = Some(id);
                }
                RefPixel {
                    rgb: quantize(colour),
                    id: PixelId {
                        surface: hit.surface,
                        shadowed,
                        reflected,
                    },
                    t: Some(hit.t),
                }
            }
            None => RefPixel {
                rgb: quantize(self.sky_colour(row, height)),
                id: PixelId {
                    surface: Surface::Sky,
                    shadowed: false,
                    reflected: None,
                },
                t: None,
            },
        }
    }
}

/// Each channel round(clamp(c, 0, 1)·255). `f64::round` rounds halves away
/// from zero, so an exact x.5 goes up.
pub fn quantize(colour: Vec3) -> Rgb888 {
    let channel = |c: f64| (c.clamp(0.0, 1.0) * 255.0).round() as u8;
    Rgb888::new(channel(colour.x), channel(colour.y), channel(colour.z))
}

/// One reference pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefPixel {
    /// The output colour.
    pub rgb: Rgb888,
    /// What the pixel shows.
    pub id: PixelId,
    /// Ray parameter of the primary hit (the primary direction is not unit
    /// length, so this is not a distance); `None` for sky.
    pub t: Option<f64>,
}

impl RefPixel {
    /// The colour as the display would get it: embedded-graphics' own
    /// Rgb888 → Rgb565 conversion.
    pub fn rgb565(&self) -> Rgb565 {
        Rgb565::from(self.rgb)
    }
}

/// A rendered reference frame, row-major from the top-left pixel.
#[derive(Clone, Debug, PartialEq)]
pub struct RefFrame {
    width: u32,
    height: u32,
    pixels: Vec<RefPixel>,
}

impl RefFrame {
    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// All pixels, row-major.
    pub fn pixels(&self) -> &[RefPixel] {
        &self.pixels
    }

    /// The pixel at (`col`, `row`). Panics when out of bounds.
    pub fn get(&self, col: u32, row: u32) -> &RefPixel {
        assert!(
            col < self.width && row < self.height,
            "({col}, {row}) is outside the frame"
        );
        &self.pixels[(row * self.width + col) as usize]
    }
}

/// Renders `scene` at `width` × `height` with the f64 reference tracer.
pub fn render_reference(scene: &RefScene, width: u32, height: u32) -> RefFrame {
    let pixels = (0..height)
        .flat_map(|row| (0..width).map(move |col| (col, row)))
        .map(|(col, row)| scene.trace_pixel(col, row, width, height))
        .collect();
    RefFrame {
        width,
        height,
        pixels,
    }
}
