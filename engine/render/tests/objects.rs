//! The world's objects beside the robot: each shape drawn in its colour at its pose, and the
//! contact-force arrows. Without any graphics adapter these tests print `SKIPPED` and pass.

mod common;

use forcelab_render::mesh::MeshData;
use forcelab_render::{
    ContactForce, FrameState, ObjectVisual, Overlays, RenderSettings, SceneGeometry, VisualShape,
};
use nalgebra::{Isometry3, Vector3, Vector4};

/// Image size of these tests.
const W: u32 = 320;
/// Image height.
const H: u32 = 240;

/// A vivid blue no other part of the scene has.
const BLUE: [f32; 4] = [0.08, 0.18, 0.92, 1.0];

/// Where the test box stands: in front of the block, clear of the arm.
const BOX_AT: [f64; 3] = [1.0, -0.7, 0.1];

/// 320×240, no overlays but the ones a test turns on.
fn settings(contact_arrows: bool) -> RenderSettings {
    RenderSettings {
        width: W,
        height: H,
        overlays: Overlays {
            force_arrow: false,
            time: false,
            force_trace: false,
            contact_arrows,
            ..Overlays::default()
        },
        ..RenderSettings::default()
    }
}

/// Whether an RGBA pixel is the shaded [`BLUE`].
fn is_blue(p: &[u8]) -> bool {
    let [r, g, b] = [p[0], p[1], p[2]].map(i32::from);
    b > r + 60 && b > g + 40
}

/// Whether an RGBA pixel is the contact arrows' purple.
fn is_purple(p: &[u8]) -> bool {
    let [r, g, b] = [p[0], p[1], p[2]].map(i32::from);
    r > 90 && b > 140 && b > g + 80 && r > g + 40
}

/// Pixels for which `test` holds.
fn count(image: &[u8], test: fn(&[u8]) -> bool) -> usize {
    image.chunks_exact(4).filter(|p| test(p)).count()
}

/// The pixel (column, row) a world point projects to with the default camera.
fn project(p: [f64; 3]) -> (usize, usize) {
    let view_proj = RenderSettings::default()
        .camera
        .view_proj(W as f32 / H as f32);
    let clip = view_proj * Vector4::new(p[0] as f32, p[1] as f32, p[2] as f32, 1.0);
    let ndc = clip.xyz() / clip.w;
    assert!(
        ndc.x.abs() < 0.9 && ndc.y.abs() < 0.9,
        "{p:?} is off the image"
    );
    let x = (ndc.x + 1.0) * 0.5 * W as f32;
    let y = (1.0 - ndc.y) * 0.5 * H as f32;
    (x as usize, y as usize)
}

/// The RGBA pixel at (column, row).
fn pixel(image: &[u8], (x, y): (usize, usize)) -> &[u8] {
    let at = (y * W as usize + x) * 4;
    &image[at..at + 4]
}

/// The arm's scene with `objects` added.
fn with_objects(arm: &common::Arm, objects: Vec<ObjectVisual>) -> SceneGeometry {
    let mut geometry = arm.geometry.clone();
    for object in objects {
        geometry.add_object(object);
    }
    geometry
}

/// A shape in [`BLUE`] at the object frame's origin.
fn blue(shape: VisualShape) -> ObjectVisual {
    ObjectVisual {
        shape,
        origin: Isometry3::identity(),
        rgba: BLUE,
    }
}

/// The arm at the golden pose, no force, with the objects at `object_poses`.
fn frame(arm: &mut common::Arm, object_poses: Vec<Isometry3<f64>>) -> FrameState {
    FrameState {
        object_poses,
        ..arm.frame(&common::Q, 0.5, 0.0)
    }
}

/// Renders `state` of `geometry`, or `None` without an adapter.
fn render(
    geometry: &SceneGeometry,
    settings: &RenderSettings,
    state: &FrameState,
) -> Option<Vec<u8>> {
    let mut renderer = common::renderer_or_skip(geometry, settings)?;
    let image = renderer.render(state).expect("frame renders").to_vec();
    if let Some(dir) = std::env::var_os("FORCELAB_DUMP") {
        let n = std::fs::read_dir(&dir).map_or(0, |d| d.count());
        let path = std::path::Path::new(&dir).join(format!("{n:03}.png"));
        forcelab_render::write_png(&path, W, H, &image).expect("dump");
    }
    Some(image)
}

/// The pose of an object frame at `p`, unrotated.
fn at(p: [f64; 3]) -> Isometry3<f64> {
    Isometry3::translation(p[0], p[1], p[2])
}

#[test]
fn a_box_object_is_drawn_in_its_colour_where_it_is() {
    let mut arm = common::arm();
    let bare = arm.geometry.clone();
    let shape = VisualShape::Box {
        size_m: [0.2, 0.2, 0.2],
    };
    let geometry = with_objects(&arm, vec![blue(shape)]);
    assert_eq!(geometry.object_count(), 1);
    assert_eq!(geometry.part_count(), bare.part_count() + 1);
    let state = frame(&mut arm, vec![at(BOX_AT)]);
    let Some(image) = render(&geometry, &settings(false), &state) else {
        return;
    };
    let empty_state = frame(&mut arm, Vec::new());
    let empty = render(&bare, &settings(false), &empty_state).expect("adapter found above");
    let centre = project(BOX_AT);
    assert!(
        is_blue(pixel(&image, centre)),
        "{:?}",
        pixel(&image, centre)
    );
    assert!(
        !is_blue(pixel(&empty, centre)),
        "{:?}",
        pixel(&empty, centre)
    );
    let (with, without) = (count(&image, is_blue), count(&empty, is_blue));
    eprintln!("blue pixels: {with} with the box, {without} without");
    // The tool's tip has a few bluish pixels of its own.
    assert!(without < 40, "{without} blue pixels without the box");
    assert!(with > without + 300, "only {with} blue pixels");
}

#[test]
fn objects_move_with_their_poses_and_shape_origins() {
    let mut arm = common::arm();
    let shape = VisualShape::Sphere { radius_m: 0.08 };
    let geometry = with_objects(&arm, vec![blue(shape.clone())]);
    let there = [1.0, -0.9, 0.3];
    let Some(here) = render(
        &geometry,
        &settings(false),
        &frame(&mut arm, vec![at(BOX_AT)]),
    ) else {
        return;
    };
    let moved = frame(&mut arm, vec![at(there)]);
    let moved = render(&geometry, &settings(false), &moved).expect("adapter found above");
    assert!(is_blue(pixel(&here, project(BOX_AT))));
    assert!(!is_blue(pixel(&here, project(there))));
    assert!(is_blue(pixel(&moved, project(there))));
    assert!(!is_blue(pixel(&moved, project(BOX_AT))));
    // The same move as the shape's origin in the object frame.
    let offset = Vector3::from(there) - Vector3::from(BOX_AT);
    let shifted = ObjectVisual {
        origin: Isometry3::translation(offset.x, offset.y, offset.z),
        ..blue(shape)
    };
    let geometry = with_objects(&arm, vec![shifted]);
    let state = frame(&mut arm, vec![at(BOX_AT)]);
    let image = render(&geometry, &settings(false), &state).expect("adapter found above");
    assert!(is_blue(pixel(&image, project(there))));
    assert!(!is_blue(pixel(&image, project(BOX_AT))));
}

#[test]
fn every_shape_is_drawn() {
    let mut arm = common::arm();
    let tetra = MeshData::from_indexed(
        &[
            Vector3::new(-0.1, -0.1, -0.1),
            Vector3::new(0.15, -0.1, -0.1),
            Vector3::new(-0.1, 0.15, -0.1),
            Vector3::new(-0.1, -0.1, 0.15),
        ],
        &[[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
    );
    let shapes = [
        ("sphere", VisualShape::Sphere { radius_m: 0.1 }),
        (
            "cylinder",
            VisualShape::Cylinder {
                radius_m: 0.08,
                length_m: 0.2,
            },
        ),
        (
            "capsule",
            VisualShape::Capsule {
                radius_m: 0.06,
                length_m: 0.15,
            },
        ),
        (
            "mesh",
            VisualShape::Mesh {
                mesh: tetra,
                scale: [1.0; 3],
            },
        ),
    ];
    let mut counts = Vec::new();
    for (name, shape) in shapes {
        let geometry = with_objects(&arm, vec![blue(shape)]);
        let state = frame(&mut arm, vec![at(BOX_AT)]);
        let Some(image) = render(&geometry, &settings(false), &state) else {
            return;
        };
        let n = count(&image, is_blue);
        eprintln!("{name}: {n} blue pixels");
        assert!(n > 150, "{name}: only {n} blue pixels");
        assert!(is_blue(pixel(&image, project(BOX_AT))), "{name}");
        counts.push(n);
    }
    // The capsule's caps make it longer than its cylinder alone.
    let cylinder_only = VisualShape::Cylinder {
        radius_m: 0.06,
        length_m: 0.15,
    };
    let geometry = with_objects(&arm, vec![blue(cylinder_only)]);
    let state = frame(&mut arm, vec![at(BOX_AT)]);
    let image = render(&geometry, &settings(false), &state).expect("adapter found above");
    let cylinder = count(&image, is_blue);
    assert!(
        counts[2] > cylinder + 50,
        "capsule {} vs its cylinder {cylinder} pixels",
        counts[2]
    );
}

#[test]
fn a_halfspace_is_drawn_over_the_ground_at_its_height() {
    let mut arm = common::arm();
    let floor_z = arm.geometry.ground_z_m;
    let geometry = with_objects(&arm, vec![blue(VisualShape::HalfSpace)]);
    let state = frame(&mut arm, vec![at([0.0, 0.0, floor_z])]);
    let Some(image) = render(&geometry, &settings(false), &state) else {
        return;
    };
    // A floor point in front of the robot, clear of it and of the block.
    let floor = project([1.0, 0.6, floor_z]);
    assert!(is_blue(pixel(&image, floor)), "{:?}", pixel(&image, floor));
    let n = count(&image, is_blue);
    eprintln!("halfspace: {n} blue pixels");
    assert!(n > (W * H / 8) as usize, "only {n} blue pixels");
    // Far beyond its square the ground shows.
    let beyond = project([-3.0, 3.0, floor_z]);
    assert!(
        !is_blue(pixel(&image, beyond)),
        "{:?}",
        pixel(&image, beyond)
    );
}

#[test]
fn contact_arrows_show_only_for_contacts_and_when_asked() {
    let mut arm = common::arm();
    let shape = VisualShape::Box {
        size_m: [0.2, 0.2, 0.2],
    };
    let geometry = with_objects(&arm, vec![blue(shape)]);
    let top = [BOX_AT[0], BOX_AT[1], BOX_AT[2] + 0.1];
    let touching = FrameState {
        contact_forces: vec![ContactForce {
            point_m: top,
            force_n: [0.0, 0.0, -25.0],
        }],
        ..frame(&mut arm, vec![at(BOX_AT)])
    };
    let Some(arrow) = render(&geometry, &settings(true), &touching) else {
        return;
    };
    let untouched = frame(&mut arm, vec![at(BOX_AT)]);
    let no_contact = render(&geometry, &settings(true), &untouched).expect("adapter found above");
    let switched_off = render(&geometry, &settings(false), &touching).expect("adapter found");
    let (with, without, off) = (
        count(&arrow, is_purple),
        count(&no_contact, is_purple),
        count(&switched_off, is_purple),
    );
    eprintln!("purple pixels: {with} with a contact, {without} without, {off} switched off");
    assert!(with > 60, "only {with} arrow pixels");
    assert_eq!((without, off), (0, 0));
    // 25 N at 1 cm/N: the arrow runs 0.25 m down from the contact point, drawn over the box.
    let mid = project([top[0], top[1], top[2] - 0.12]);
    assert!(is_purple(pixel(&arrow, mid)), "{:?}", pixel(&arrow, mid));
    assert!(!is_purple(pixel(&no_contact, mid)));
    // A force twice as large draws a longer arrow.
    let mut harder = touching.clone();
    harder.contact_forces[0].force_n[2] = -50.0;
    let longer = render(&geometry, &settings(true), &harder).expect("adapter found above");
    let more = count(&longer, is_purple);
    assert!(more > with * 3 / 2, "{more} vs {with} arrow pixels");
}

#[test]
fn a_contact_arrow_points_along_the_force() {
    let mut arm = common::arm();
    let geometry = arm.geometry.clone();
    let point = [1.0, -0.7, 0.4];
    let along = |force_n: [f64; 3], arm: &mut common::Arm| FrameState {
        contact_forces: vec![ContactForce {
            point_m: point,
            force_n,
        }],
        ..frame(arm, Vec::new())
    };
    let Some(down) = render(
        &geometry,
        &settings(true),
        &along([0.0, 0.0, -20.0], &mut arm),
    ) else {
        return;
    };
    let up = render(
        &geometry,
        &settings(true),
        &along([0.0, 0.0, 20.0], &mut arm),
    )
    .expect("adapter found above");
    let below = project([point[0], point[1], point[2] - 0.1]);
    let above = project([point[0], point[1], point[2] + 0.1]);
    assert!(is_purple(pixel(&down, below)) && !is_purple(pixel(&down, above)));
    assert!(is_purple(pixel(&up, above)) && !is_purple(pixel(&up, below)));
}

#[test]
fn a_wrong_object_pose_count_is_an_error_not_a_panic() {
    let mut arm = common::arm();
    let geometry = with_objects(&arm, vec![blue(VisualShape::Sphere { radius_m: 0.1 })]);
    let Some(mut renderer) = common::renderer_or_skip(&geometry, &settings(false)) else {
        return;
    };
    let err = renderer
        .render(&frame(&mut arm, Vec::new()))
        .expect_err("missing object pose rejected");
    assert!(err.to_string().contains("object poses"), "{err}");
}

#[test]
fn indexed_meshes_are_flat_and_skip_bad_indices() {
    let corners = [
        Vector3::new(0.0, 0.0, 0.0),
        Vector3::new(1.0, 0.0, 0.0),
        Vector3::new(0.0, 1.0, 0.0),
    ];
    let mesh = MeshData::from_indexed(&corners, &[[0, 1, 2], [0, 1, 7]]);
    assert_eq!(mesh.indices.len(), 3);
    assert!(mesh.vertices.iter().all(|v| v.normal == [0.0, 0.0, 1.0]));
    let (lo, hi) = mesh.bounds();
    assert_eq!((lo, hi), ([0.0; 3], [1.0, 1.0, 0.0]));
    // An empty mesh adds an object with nothing to draw.
    let mut geometry = common::arm().geometry;
    let parts = geometry.part_count();
    let empty = VisualShape::Mesh {
        mesh: MeshData::default(),
        scale: [1.0; 3],
    };
    let index = geometry.add_object(blue(empty));
    assert_eq!((index, geometry.part_count()), (0, parts));
}

#[test]
fn a_link_object_moves_with_its_link() {
    let mut arm = common::arm();
    let tcp = arm.model.link_index("tcp").expect("the arm has a tcp link");
    let mut geometry = arm.geometry.clone();
    let beside = Isometry3::translation(0.0, 0.0, -0.06);
    let ball = blue(VisualShape::Sphere { radius_m: 0.04 });
    geometry
        .add_link_object(tcp, &beside, ball.clone())
        .expect("the link exists");
    assert_eq!(geometry.object_count(), 0, "a link object needs no pose");
    let err = geometry
        .add_link_object(arm.model.links.len(), &beside, ball)
        .expect_err("no such link");
    assert!(err.to_string().contains("links"), "{err}");
    let mut turned = common::Q;
    turned[0] += 0.5;
    let centre = |arm: &mut common::Arm, q: &[f64]| {
        let p = arm.dynamics.link_poses(&arm.model, q)[tcp] * beside;
        project(p.translation.vector.into())
    };
    let (here, there) = (centre(&mut arm, &common::Q), centre(&mut arm, &turned));
    let state = frame(&mut arm, Vec::new());
    let Some(image) = render(&geometry, &settings(false), &state) else {
        return;
    };
    let moved = FrameState {
        link_poses: arm.dynamics.link_poses(&arm.model, &turned).to_vec(),
        ..state
    };
    let moved = render(&geometry, &settings(false), &moved).expect("adapter found above");
    assert!(is_blue(pixel(&image, here)) && !is_blue(pixel(&image, there)));
    assert!(is_blue(pixel(&moved, there)) && !is_blue(pixel(&moved, here)));
}
