//! Scene validation: each out-of-range value is refused with an error that
//! names its field, and the limits themselves are accepted.

use embedded_graphics::prelude::Size;
use fixray::prelude::*;
use fixray::{
    scenes, Camera, ExactRenderer, Field, Light, Rgb, Scene, SceneError, Sphere, Vec3, I16F16,
    U1F31,
};

fn standard_spheres() -> [Sphere; 3] {
    *scenes::table().spheres()
}

fn rebuild(camera: Camera, spheres: [Sphere; 3], light: Light) -> Result<Scene<3>, SceneError> {
    let scene = scenes::table();
    Scene::new(camera, scene.table().copied(), spheres, light, *scene.sky())
}

fn field_of(result: Result<Scene<3>, SceneError>) -> Field {
    result.expect_err("must be refused").field()
}

#[test]
fn coordinates_at_the_limit_are_accepted_and_one_delta_past_refused() {
    let scene = scenes::table();
    let mut camera = *scene.camera();
    camera.eye = Vec3::lit("1024", "1024", "-1024");
    assert!(scene.with_camera(camera).is_ok());
    camera.eye.x = I16F16::lit("1024") + I16F16::DELTA;
    let err = scene.with_camera(camera).unwrap_err();
    assert_eq!(err.field(), Field::CameraEye);
    assert_eq!(
        err.to_string(),
        "camera.eye out of range: must be |coordinate| ≤ 1024"
    );
}

#[test]
fn sphere_fields_are_named_with_their_index() {
    let scene = scenes::table();
    let mut spheres = standard_spheres();
    spheres[2].centre.z = I16F16::lit("-1025");
    assert_eq!(
        field_of(rebuild(*scene.camera(), spheres, *scene.light())),
        Field::SphereCentre(2)
    );

    let mut spheres = standard_spheres();
    spheres[1].radius = I16F16::ZERO;
    let err = rebuild(*scene.camera(), spheres, *scene.light()).unwrap_err();
    assert_eq!(err.field(), Field::SphereRadius(1));
    assert!(err
        .to_string()
        .starts_with("spheres[1].radius out of range"));

    // The smallest and largest radii are accepted.
    let mut spheres = standard_spheres();
    spheres[0].radius = I16F16::DELTA;
    spheres[1].radius = I16F16::lit("1024");
    assert!(rebuild(*scene.camera(), spheres, *scene.light()).is_ok());

    let mut spheres = standard_spheres();
    spheres[0].albedo = Rgb::new(U1F31::ONE + U1F31::DELTA, U1F31::ONE, U1F31::ONE);
    assert_eq!(
        field_of(rebuild(*scene.camera(), spheres, *scene.light())),
        Field::SphereAlbedo(0)
    );
}

#[test]
fn field_of_view_limits() {
    let scene = scenes::table();
    let mut camera = *scene.camera();
    for (fov_deg, ok) in [
        ("1", true),
        ("150", true),
        ("0.99", false),
        ("150.01", false),
    ] {
        camera.fov_deg = I16F16::lit(fov_deg);
        assert_eq!(scene.with_camera(camera).is_ok(), ok, "fov {fov_deg}");
    }
    camera.fov_deg = I16F16::lit("0.5");
    assert_eq!(
        scene.with_camera(camera).unwrap_err().field(),
        Field::CameraFovDeg
    );
}

#[test]
fn degenerate_cameras_are_refused() {
    let scene = scenes::table();
    let mut camera = *scene.camera();
    camera.target = camera.eye;
    assert_eq!(
        scene.with_camera(camera).unwrap_err().field(),
        Field::CameraTarget
    );

    let mut camera = *scene.camera();
    camera.up = Vec3::lit("0", "0", "0");
    assert_eq!(
        scene.with_camera(camera).unwrap_err().field(),
        Field::CameraUp
    );

    // Looking straight down with world up (0, 1, 0): up ∥ view.
    let mut camera = *scene.camera();
    camera.target = Vec3::new(camera.eye.x, I16F16::ZERO, camera.eye.z);
    let err = scene.with_camera(camera).unwrap_err();
    assert_eq!(err.field(), Field::CameraUp);
    assert!(matches!(err, SceneError::Degenerate { .. }));
}

#[test]
fn light_must_have_a_direction_and_ambient_at_most_one() {
    let scene = scenes::table();
    let dark = Light::new(Vec3::lit("0", "0", "0"), U1F31::lit("0.15"));
    assert_eq!(
        field_of(rebuild(*scene.camera(), standard_spheres(), dark)),
        Field::LightToward
    );
    let bright = Light::new(scene.light().toward, U1F31::ONE + U1F31::DELTA);
    assert_eq!(
        field_of(rebuild(*scene.camera(), standard_spheres(), bright)),
        Field::LightAmbient
    );
}

#[test]
fn frame_sizes_are_validated() {
    let scene = scenes::table();
    let refused = |width, height| {
        ExactRenderer::new(&scene, Size::new(width, height))
            .unwrap_err()
            .field()
    };
    assert_eq!(refused(0, 10), Field::Width);
    assert_eq!(refused(10, 0), Field::Height);
    assert_eq!(refused(4097, 1024), Field::Width);
    assert_eq!(refused(17, 1), Field::Width);
    assert_eq!(refused(1, 17), Field::Height);
    for (width, height) in [(1, 1), (16, 1), (1, 16), (4096, 4096), (4096, 256)] {
        assert!(
            ExactRenderer::new(&scene, Size::new(width, height)).is_ok(),
            "{width}x{height}"
        );
    }
}

/// Corners of the validated range render without overflow. Tests build
/// with `overflow-checks = true`, so any wrap in the pixel path panics here.
#[test]
fn extreme_valid_scenes_render_without_overflow() {
    use embedded_graphics::pixelcolor::Rgb565;
    use fixray_tests::FrameBuffer;

    let white = Rgb::lit("1", "1", "1");
    let corner = Vec3::lit("1024", "1024", "-1024");
    let far_corner = Vec3::lit("-1024", "-1024", "1024");
    let cameras = [
        // From one corner of the range to the opposite one, widest view.
        Camera::new(
            corner,
            far_corner,
            Vec3::lit("0", "1", "0"),
            I16F16::lit("150"),
        ),
        // Narrowest view, tiny up vector.
        Camera::new(
            far_corner,
            corner,
            Vec3::new(I16F16::ZERO, I16F16::DELTA, I16F16::ZERO),
            I16F16::lit("1"),
        ),
    ];
    let spheres = [
        Sphere::new(Vec3::lit("0", "0", "0"), I16F16::lit("1024"), white),
        Sphere::new(far_corner, I16F16::lit("1024"), white),
        Sphere::new(corner, I16F16::DELTA, white),
    ];
    let table = fixray::Table::new(
        I16F16::lit("-1024"),
        I16F16::lit("1024"),
        white,
        Rgb::lit("0", "0", "0"),
    );
    let light = Light::new(Vec3::lit("1024", "-1024", "1024"), U1F31::ONE);
    for camera in cameras {
        let scene = Scene::new(camera, Some(table), spheres, light, *scenes::table().sky())
            .expect("a scene at the limits is valid");
        for (width, height) in [(64, 4), (4, 64), (33, 17)] {
            let renderer = ExactRenderer::new(&scene, Size::new(width, height)).unwrap();
            let mut frame = FrameBuffer::new(width, height, Rgb565::new(1, 2, 3));
            renderer
                .draw(&mut frame)
                .unwrap_or_else(|never| match never {});
        }
    }
}
