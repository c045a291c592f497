//! Scenes with `[[objects]]` on film: real scene files (the DD Arm II in its tool-down pose)
//! read, prepared and simulated by the plant, then drawn through [`Look`] and its
//! [`forcelab_film::Poser`] as `forcelab render` and `forcelab run --video` draw them. Without
//! any graphics adapter the rendering tests print `SKIPPED` and pass.

use forcelab_film::{render_settings, Look, DEFAULT_OBJECT_RGBA};
use forcelab_plant::Plant;
use forcelab_render::{CameraSpec, FrameState, RenderError, Renderer, SceneGeometry};
use forcelab_runtime::{prepare, Prepared, StepView};
use forcelab_scene::{load_scene, Scene};
use nalgebra::Vector4;
use std::path::PathBuf;

/// The arm in arm_press's tool-down pose (tcp at (0.564, 0, 0.151) m), 320×240 film with no
/// text overlays, and `extra` (objects, environment, more `[video]` keys).
fn scene(name: &str, video: &str, extra: &str) -> Scene {
    let urdf = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../robots/dd_arm_ii/dd_arm_ii.urdf")
        .canonicalize()
        .expect("the DD Arm II URDF exists");
    let text = format!(
        r#"name = "{name}"
duration_s = 1.0
seed = 1

[timing]
control_rate_hz = 300.0

[robot]
urdf = "{urdf}"
tool_link = "tcp"
contact_links = ["end_effector"]

[robot.initial_q]
j2 = 0.35
j3 = -1.92

[controller]
plugin = "joint_pd"

[video]
width_px = 320
height_px = 240
overlay_time = false
overlay_force_trace = false
{video}

{extra}
"#,
        urdf = urdf.display()
    );
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("film-objects");
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).expect("scene written");
    load_scene(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A fixed box object: name, colour (or none), centre and size, m.
fn fixed_box(name: &str, color: Option<[f64; 3]>, at: [f64; 3], size: [f64; 3]) -> String {
    let color = color.map_or(String::new(), |c| format!("color = {c:?}\n"));
    format!(
        r#"
[[objects]]
name = "{name}"
{color}[objects.pose]
position_m = {at:?}
[objects.geometry]
shape = "box"
size_m = {size:?}
[objects.mount]
type = "fixed"
"#
    )
}

/// An aluminium `[environment]` block under the tool, as in arm_press.
const ENVIRONMENT: &str = r#"
[environment]
preset = "aluminium"
surface_point_m = [0.564, 0.0, 0.141]
surface_normal = [0.0, 0.0, 1.0]
size_m = [0.2, 0.2, 0.05]
"#;

/// A vivid blue no other part of the scene has.
const BLUE: [f64; 3] = [0.08, 0.18, 0.92];

/// Where the test box stands: in front of the block, clear of the arm.
const BOX_AT: [f64; 3] = [1.0, -0.7, 0.1];

/// The scene's model and plant, after `steps` physics steps with no joint efforts.
struct Sim {
    /// The scene.
    scene: Scene,
    /// The robot as simulated (`prepared.model`) and the plant's configuration.
    prepared: Prepared,
    /// The plant.
    plant: Plant,
}

impl Sim {
    /// Prepares `scene` and builds its plant.
    fn new(scene: Scene) -> Self {
        let prepared = prepare(&scene).expect("the scene prepares");
        let plant = Plant::new(&prepared.model, &prepared.plant).expect("the plant builds");
        Self {
            scene,
            prepared,
            plant,
        }
    }

    /// Steps the plant `steps` times.
    fn step(&mut self, steps: usize) {
        for _ in 0..steps {
            self.plant.step();
        }
    }

    /// The view the runtime gives observers now.
    fn view(&self) -> StepView<'_> {
        StepView {
            time_s: self.plant.steps() as f64 * self.plant.dt_s(),
            plant: &self.plant,
            model: &self.prepared.model,
            force_measured_n: f64::NAN,
        }
    }

    /// The scene's geometry and the frame now, as the film draws them.
    fn frame(&self) -> (SceneGeometry, FrameState) {
        let look = Look::of(&self.scene);
        let view = self.view();
        let geometry = look.geometry(&view).expect("the geometry builds");
        (geometry, look.poser(&view).frame(&view))
    }

    /// The image now, or `None` without a graphics adapter.
    fn render(&self) -> Option<Vec<u8>> {
        let settings = render_settings(&self.scene.video.clone().unwrap_or_default());
        let (geometry, frame) = self.frame();
        let mut renderer = match Renderer::new(&geometry, &settings) {
            Ok(r) => r,
            Err(e @ RenderError::NoAdapter { .. }) => {
                eprintln!("SKIPPED (no graphics adapter): {e}");
                return None;
            }
            Err(e) => panic!("renderer: {e}"),
        };
        let image = renderer.render(&frame).expect("the frame renders").to_vec();
        let png = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
            .join("film-objects")
            .join(format!("{}_{}.png", self.scene.name, self.plant.steps()));
        forcelab_render::write_png(&png, settings.width, settings.height, &image)
            .expect("PNG written");
        Some(image)
    }
}

/// Whether an RGBA pixel is the shaded [`BLUE`].
fn is_blue(p: &[u8]) -> bool {
    let [r, g, b] = [p[0], p[1], p[2]].map(i32::from);
    b > r + 60 && b > g + 40
}

/// A yellow no other part of the scene has.
const YELLOW: [f64; 3] = [0.95, 0.85, 0.08];

/// Where the attached test object sits in the tcp frame: beyond the tip along the tool (x).
const PEG_AT: [f64; 3] = [0.08, 0.0, 0.0];

/// Whether an RGBA pixel is the shaded [`YELLOW`].
fn is_yellow(p: &[u8]) -> bool {
    let [r, g, b] = [p[0], p[1], p[2]].map(i32::from);
    r > b + 80 && g > b + 60 && (r - g).abs() < 60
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

/// The RGBA pixel a world point projects to with the default camera at 320×240.
fn pixel_at(image: &[u8], p: [f64; 3]) -> [u8; 4] {
    let view_proj = CameraSpec::default().view_proj(320.0 / 240.0);
    let clip = view_proj * Vector4::new(p[0] as f32, p[1] as f32, p[2] as f32, 1.0);
    let ndc = clip.xyz() / clip.w;
    assert!(
        ndc.x.abs() < 0.9 && ndc.y.abs() < 0.9,
        "{p:?} is off the image"
    );
    let x = ((ndc.x + 1.0) * 0.5 * 320.0) as usize;
    let y = ((1.0 - ndc.y) * 0.5 * 240.0) as usize;
    let at = (y * 320 + x) * 4;
    [image[at], image[at + 1], image[at + 2], image[at + 3]]
}

#[test]
fn the_environment_stays_the_block_and_the_other_objects_are_added() {
    let objects = fixed_box("crate", Some(BLUE), BOX_AT, [0.2; 3])
        + &fixed_box("plain", None, [1.0, 0.6, 0.1], [0.2; 3]);
    let with = Sim::new(scene(
        "env_and_objects",
        "",
        &(ENVIRONMENT.to_string() + &objects),
    ));
    let without = Sim::new(scene("env_only", "", ENVIRONMENT));
    assert_eq!(with.plant.object_count(), 3, "the environment is object 0");
    let (geometry, frame) = with.frame();
    let (bare, bare_frame) = without.frame();
    assert!(geometry.has_block() && bare.has_block());
    assert_eq!(geometry.object_count(), 2);
    assert_eq!(geometry.part_count(), bare.part_count() + 2);
    assert_eq!(frame.object_poses.len(), 2);
    assert_eq!(bare_frame.object_poses.len(), 0);
    assert_eq!(frame.block_pose, bare_frame.block_pose);
    let centre = frame.object_poses[0].translation.vector;
    assert!((centre - nalgebra::Vector3::from(BOX_AT)).norm() < 1e-12);
}

#[test]
fn objects_are_drawn_in_their_colours_beside_the_block() {
    let objects = fixed_box("crate", Some(BLUE), BOX_AT, [0.2; 3])
        + &fixed_box("plain", None, [1.0, 0.6, 0.1], [0.2; 3]);
    let with = Sim::new(scene("coloured", "", &(ENVIRONMENT.to_string() + &objects)));
    let Some(image) = with.render() else {
        return;
    };
    let bare = Sim::new(scene("uncoloured", "", ENVIRONMENT))
        .render()
        .expect("adapter found above");
    let (blue, bare_blue) = (count(&image, is_blue), count(&bare, is_blue));
    eprintln!("blue pixels: {blue} with the objects, {bare_blue} without");
    assert!(is_blue(&pixel_at(&image, BOX_AT)));
    assert!(!is_blue(&pixel_at(&bare, BOX_AT)));
    assert!(blue > bare_blue + 300, "{blue} vs {bare_blue} blue pixels");
    // The object without a colour is the default grey (lit: its channels in the same ratios),
    // darker than the floor behind it.
    let plain = pixel_at(&image, [1.0, 0.6, 0.2]);
    let floor = pixel_at(&bare, [1.0, 0.6, 0.2]);
    let [r, g, b] = [plain[0], plain[1], plain[2]].map(f32::from);
    let [dr, dg, db, _] = DEFAULT_OBJECT_RGBA;
    assert!(
        (g / r - dg / dr).abs() < 0.1 && (b / r - db / dr).abs() < 0.1,
        "{plain:?}"
    );
    assert!(
        r + 20.0 < f32::from(floor[0]),
        "{plain:?} vs the floor's {floor:?}"
    );
    // The block is drawn as before: its top looks the same with and without the objects.
    let top = [0.564, 0.06, 0.141];
    assert_eq!(pixel_at(&image, top), pixel_at(&bare, top));
}

#[test]
fn a_moving_object_is_drawn_where_the_plant_has_it() {
    let moving = format!(
        r#"
[[objects]]
name = "shuttle"
color = {BLUE:?}
[objects.pose]
position_m = {BOX_AT:?}
[objects.geometry]
shape = "sphere"
radius_m = 0.06
[objects.mount]
type = "moving"
points = [[0.0, 0.0, 0.0, 0.0], [0.05, 0.0, 0.0, 0.3]]
"#
    );
    let mut sim = Sim::new(scene("moving", "", &moving));
    let Some(start) = sim.render() else {
        return;
    };
    let steps = (0.06 / sim.plant.dt_s()).ceil() as usize;
    sim.step(steps);
    let (_, frame) = sim.frame();
    let pose = sim.plant.object_pose(0).expect("the object exists");
    assert_eq!(frame.object_poses, vec![pose]);
    let up = [BOX_AT[0], BOX_AT[1], BOX_AT[2] + 0.3];
    assert!((pose.translation.vector - nalgebra::Vector3::from(up)).norm() < 1e-9);
    let later = sim.render().expect("adapter found above");
    assert!(is_blue(&pixel_at(&start, BOX_AT)) && !is_blue(&pixel_at(&start, up)));
    assert!(is_blue(&pixel_at(&later, up)) && !is_blue(&pixel_at(&later, BOX_AT)));
}

/// A pad under the tool, its top `gap_m` below the tcp's nominal height (the tcp starts
/// 0.4 mm above it; with no joint efforts the arm, about 37 kg of it, settles on the pad).
fn pad(gap_m: f64) -> String {
    let top = 0.151 - gap_m;
    fixed_box(
        "pad",
        Some([0.3, 0.75, 0.3]),
        [0.564, 0.0, top - 0.025],
        [0.2, 0.2, 0.05],
    )
}

#[test]
fn contact_arrows_show_the_robots_force_on_objects_it_touches() {
    let arrows = "overlay_contact_arrows = true\nforce_arrow_m_per_n = 0.001";
    let mut touching = Sim::new(scene("pad_touching", arrows, &pad(0.0)));
    touching.step(150);
    let (point, force) = touching
        .plant
        .object_contact_force(0)
        .expect("the tool presses on the pad");
    eprintln!("force {force:?} N at {point:?} m");
    assert!(force.z < 0.0, "the robot pushes the pad down: {force:?}");
    let (_, frame) = touching.frame();
    assert_eq!(frame.contact_forces.len(), 1);
    assert_eq!(frame.contact_forces[0].force_n, <[f64; 3]>::from(force));
    let Some(arrow) = touching.render() else {
        return;
    };
    // Drawn from the contact point along the force, 1 mm per newton.
    let mid = point + force * 0.001 * 0.5;
    assert!(is_purple(&pixel_at(&arrow, mid.into())), "{mid:?}");
    let mut apart = Sim::new(scene("pad_apart", arrows, &pad(0.05)));
    apart.step(150);
    assert!(apart.plant.object_contact_force(0).is_none());
    assert!(apart.frame().1.contact_forces.is_empty());
    let no_contact = apart.render().expect("adapter found above");
    let mut off = Sim::new(scene("pad_arrows_off", "", &pad(0.0)));
    off.step(150);
    let switched_off = off.render().expect("adapter found above");
    let (with, without, hidden) = (
        count(&arrow, is_purple),
        count(&no_contact, is_purple),
        count(&switched_off, is_purple),
    );
    eprintln!("purple pixels: {with} in contact, {without} apart, {hidden} switched off");
    assert!(with > 30, "only {with} arrow pixels");
    assert_eq!((without, hidden), (0, 0));
}

#[test]
fn an_attached_object_rides_its_link() {
    let peg = format!(
        r#"
[[objects]]
name = "peg"
color = {YELLOW:?}
[objects.pose]
position_m = {PEG_AT:?}
[objects.geometry]
shape = "sphere"
radius_m = 0.04
[objects.mount]
type = "attached"
link = "tcp"
"#
    );
    let sim = Sim::new(scene("attached", "", &peg));
    let bare = Sim::new(scene("unattached", "", ""));
    assert_eq!(
        sim.plant.object_count(),
        0,
        "an attached object is part of the robot"
    );
    let (geometry, frame) = sim.frame();
    assert_eq!(geometry.object_count(), 0);
    assert!(frame.object_poses.is_empty());
    let Some(image) = sim.render() else {
        return;
    };
    let bare = bare.render().expect("adapter found above");
    let tcp = sim
        .prepared
        .model
        .link_index("tcp")
        .expect("the arm has a tcp link");
    let tip = sim.plant.link_pose(tcp).expect("the tcp has a pose");
    let centre = tip * nalgebra::Point3::from(PEG_AT);
    assert!(is_yellow(&pixel_at(&image, centre.coords.into())));
    assert!(!is_yellow(&pixel_at(&bare, centre.coords.into())));
    let (with, without) = (count(&image, is_yellow), count(&bare, is_yellow));
    assert!(with > without + 30, "{with} vs {without} yellow pixels");
}
