//! Mesh loading (STL binary / ASCII, OBJ), primitives, and mesh visuals in a scene.

use forcelab_model::{parse_urdf, LoadOptions};
use forcelab_render::mesh::MeshData;
use forcelab_render::{RenderError, SceneGeometry};
use std::path::{Path, PathBuf};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
}

fn is_unit(n: [f32; 3]) -> bool {
    ((n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt() - 1.0).abs() < 1e-5
}

#[test]
fn binary_stl_loads_with_face_normals() {
    let mesh = MeshData::load(&fixture("two_tris_binary.stl")).expect("loads");
    assert_eq!(mesh.indices.len(), 6);
    assert_eq!(mesh.vertices[0].normal, [0.0, 0.0, 1.0]);
    assert_eq!(mesh.vertices[3].normal, [1.0, 0.0, 0.0]);
    assert_eq!(mesh.bounds(), ([0.0; 3], [1.0; 3]));
}

#[test]
fn ascii_stl_loads() {
    let mesh = MeshData::load(&fixture("tri_ascii.stl")).expect("loads");
    assert_eq!(mesh.indices.len(), 3);
    assert_eq!(mesh.vertices[2].position, [0.0, 3.0, 0.0]);
    assert_eq!(mesh.vertices[0].normal, [0.0, 0.0, 1.0]);
}

#[test]
fn obj_loads_with_given_and_computed_normals() {
    let mesh = MeshData::load(&fixture("tetra.obj")).expect("loads");
    assert_eq!(mesh.indices.len(), 12);
    assert_eq!(mesh.vertices[0].normal, [0.0, 0.0, -1.0]);
    assert!(mesh.vertices.iter().all(|v| is_unit(v.normal)));
}

#[test]
fn obj_polygons_are_fan_triangulated_and_negative_indices_work() {
    let quad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf -4 -3 -2 -1\n";
    let mesh = MeshData::from_triangles(&forcelab_meshes::parse_obj(quad).expect("parses"));
    assert_eq!(mesh.indices.len(), 6);
    assert!(forcelab_meshes::parse_obj("v 0 0 0\nf 1 2 3\n").is_err());
}

#[test]
fn bad_meshes_are_errors_naming_the_file() {
    let missing = MeshData::load(Path::new("/nonexistent/part.stl"));
    assert!(matches!(missing, Err(RenderError::Io { .. })));
    // A directory (or a FIFO, a device) is refused before reading, once in the message.
    let dir = std::env::temp_dir().join("forcelab_render_dir.stl");
    std::fs::create_dir_all(&dir).expect("temp dir");
    let err = MeshData::load(&dir).expect_err("a directory is no mesh");
    assert_eq!(
        err.to_string(),
        format!(
            "mesh {}: it is a directory, not a regular file",
            dir.display()
        )
    );
    let dae = std::env::temp_dir().join("forcelab_render_part.dae");
    std::fs::write(&dae, "<COLLADA/>").expect("temp file");
    let err = MeshData::load(&dae).expect_err("dae unsupported");
    assert!(matches!(err, RenderError::Mesh { .. }));
    assert!(
        err.to_string().contains("forcelab_render_part.dae"),
        "{err}"
    );
}

#[test]
fn primitives_are_closed_with_unit_normals() {
    for mesh in [
        MeshData::unit_box(),
        MeshData::unit_cylinder(),
        MeshData::unit_sphere(),
        MeshData::unit_cone(),
    ] {
        assert_eq!(mesh.indices.len() % 3, 0);
        assert!(mesh
            .indices
            .iter()
            .all(|&i| (i as usize) < mesh.vertices.len()));
        assert!(mesh.vertices.iter().all(|v| is_unit(v.normal)));
        let (lo, hi) = mesh.bounds();
        assert!(
            lo.iter().zip(hi).all(|(l, h)| h - l > 0.99),
            "{lo:?} {hi:?}"
        );
    }
}

#[test]
fn urdf_mesh_visuals_are_loaded_into_the_scene() {
    let urdf = format!(
        r#"<robot name="m">
  <link name="base"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><geometry><mesh filename="{}" scale="0.1 0.1 0.1"/></geometry></visual>
    <visual><geometry><mesh filename="{}"/></geometry></visual>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
  </link>
</robot>"#,
        fixture("tetra.obj").display(),
        fixture("two_tris_binary.stl").display()
    );
    let model = parse_urdf(&urdf, &fixture("m.urdf"), &LoadOptions::default())
        .expect("urdf parses")
        .model;
    let scene = SceneGeometry::from_model(&model, None).expect("scene builds");
    assert_eq!(scene.part_count(), 3);
    assert!(!scene.has_block());
    assert!(
        (scene.ground_z_m - -0.05).abs() < 1e-6,
        "{}",
        scene.ground_z_m
    );
}
