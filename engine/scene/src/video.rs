//! The optional `[video]` table: image size, frame rate, slow motion, background, camera and
//! overlays of `forcelab run --video` and `forcelab render`. Absent keys take the renderer's
//! defaults (`forcelab_render::RenderSettings::default()`, 30 fps, real time).

use crate::error::SceneError;
use crate::ranges::{self, VIDEO_MAX_FRAMES, VIDEO_SPEED};
use crate::reader::{number_text, Bounds, Field, Result, Table};

/// `[video]`: how a run is filmed.
#[derive(Debug, Clone, PartialEq)]
pub struct VideoSpec {
    /// Image width, pixels: even, 16…7680 (640).
    pub width_px: u32,
    /// Image height, pixels: even, 16…7680 (480).
    pub height_px: u32,
    /// Video frames per second, in (0, 240] (30).
    pub fps: f64,
    /// Simulated seconds per video second, in [`VIDEO_SPEED`] (1; 0.05 = 20× slow motion).
    pub speed: f64,
    /// Background colour, RGBA 0…1.
    pub background_rgba: [f64; 4],
    /// Camera position, world, m.
    pub camera_eye_m: [f64; 3],
    /// Point the camera looks at, world, m.
    pub camera_target_m: [f64; 3],
    /// Camera up direction (need not be unit).
    pub camera_up: [f64; 3],
    /// Vertical field of view, degrees, in (0, 170].
    pub camera_fov_deg: f64,
    /// Draw the measured force as a 3D arrow at the tool.
    pub overlay_force_arrow: bool,
    /// Arrow length per newton, m/N, > 0 (the force arrow and the contact arrows).
    pub force_arrow_m_per_n: f64,
    /// Draw the robot's force on each `[[objects]]` entry it touches as a 3D arrow from the
    /// contact point along the force, `force_arrow_m_per_n` × |F| long (false).
    pub overlay_contact_arrows: bool,
    /// Print the simulated time, top left.
    pub overlay_time: bool,
    /// Draw a force-vs-time trace, bottom right.
    pub overlay_force_trace: bool,
    /// MSAA samples: 1 or 4.
    pub msaa: u32,
}

impl Default for VideoSpec {
    /// The renderer's defaults: 640×480 at 30 fps in real time, its camera, all overlays but the
    /// contact arrows, 4× MSAA.
    fn default() -> Self {
        Self {
            width_px: 640,
            height_px: 480,
            fps: 30.0,
            speed: 1.0,
            background_rgba: [0.86, 0.89, 0.93, 1.0],
            camera_eye_m: [2.2, -2.3, 1.55],
            camera_target_m: [0.3, 0.0, 0.2],
            camera_up: [0.0, 0.0, 1.0],
            camera_fov_deg: 40.0,
            overlay_force_arrow: true,
            force_arrow_m_per_n: 0.01,
            overlay_contact_arrows: false,
            overlay_time: true,
            overlay_force_trace: true,
            msaa: 4,
        }
    }
}

impl VideoSpec {
    /// Frames a video of `duration_s` simulated seconds holds: ⌊duration · fps / speed⌋ + 1
    /// (frame 0 at t = 0). A float: unchecked settings can ask for more than any integer.
    pub fn frame_count(&self, duration_s: f64) -> f64 {
        (duration_s * self.fps / self.speed).floor() + 1.0
    }

    /// Whether a video of `duration_s` stays within [`VIDEO_MAX_FRAMES`]; the error says how
    /// many frames it would have and what to change.
    pub fn check_frames(&self, duration_s: f64) -> std::result::Result<(), String> {
        let frames = self.frame_count(duration_s);
        if frames <= VIDEO_MAX_FRAMES as f64 {
            return Ok(());
        }
        Err(format!(
            "{} s at {} fps and speed {} is {} frames, more than the {VIDEO_MAX_FRAMES} a video \
             may have: raise the speed or lower the fps",
            number_text(duration_s),
            number_text(self.fps),
            number_text(self.speed),
            number_text(frames)
        ))
    }
}

/// Smallest and largest image side, pixels.
pub const VIDEO_SIDE_PX: (u32, u32) = (16, 7680);
/// Highest frame rate, frames per second.
pub const VIDEO_MAX_FPS: f64 = 240.0;

/// Reads `[video]` of a scene of `duration_s` (whose video must stay within
/// [`VIDEO_MAX_FRAMES`]).
pub(crate) fn read_video(mut t: Table<'_>, duration_s: f64) -> Result<VideoSpec> {
    let d = VideoSpec::default();
    let mut spec = VideoSpec {
        width_px: opt_or(&mut t, "width_px", side_px, d.width_px)?,
        height_px: opt_or(&mut t, "height_px", side_px, d.height_px)?,
        fps: number_or(
            &mut t,
            "fps",
            Bounds::POSITIVE.at_most(VIDEO_MAX_FPS),
            d.fps,
        )?,
        speed: number_or(&mut t, "speed", VIDEO_SPEED, d.speed)?,
        background_rgba: opt_or(&mut t, "background_rgba", unit_fixed, d.background_rgba)?,
        ..d
    };
    read_camera(&mut t, &mut spec)?;
    read_overlays(&mut t, &mut spec)?;
    spec.msaa = opt_or(&mut t, "msaa", msaa, d.msaa)?;
    t.finish()?;
    if let Err(message) = spec.check_frames(duration_s) {
        let key = if t.opt("speed").is_some() {
            "speed"
        } else {
            "fps"
        };
        return Err(match t.opt(key) {
            Some(f) => f.error(message),
            None => t.error(key, message),
        });
    }
    Ok(spec)
}

/// The `camera_*` keys; the eye must differ from the target and `up` must not be along the view.
fn read_camera(t: &mut Table<'_>, spec: &mut VideoSpec) -> Result<()> {
    let eye = t.opt("camera_eye_m");
    let target = t.opt("camera_target_m");
    let up = t.opt("camera_up");
    for (field, value, bounds) in [
        (&eye, &mut spec.camera_eye_m, ranges::CAMERA_POINT_M),
        (&target, &mut spec.camera_target_m, ranges::CAMERA_POINT_M),
        (&up, &mut spec.camera_up, ranges::CAMERA_UP),
    ] {
        if let Some(f) = field {
            *value = f.fixed(bounds)?;
        }
    }
    let view = sub(spec.camera_target_m, spec.camera_eye_m);
    if norm(view) < 1e-9 {
        let blame = target.as_ref().or(eye.as_ref());
        return Err(located(
            t,
            blame,
            "camera_target_m",
            "must differ from camera_eye_m",
        ));
    }
    let u = spec.camera_up;
    if norm(cross(u, view)) <= 1e-6 * norm(u) * norm(view) {
        let message = "camera_up must be non-zero and not along the view direction";
        let blame = up.as_ref().or(target.as_ref()).or(eye.as_ref());
        return Err(located(t, blame, "camera_up", message));
    }
    spec.camera_fov_deg = number_or(
        t,
        "camera_fov_deg",
        Bounds::POSITIVE.at_most(170.0),
        spec.camera_fov_deg,
    )?;
    Ok(())
}

/// An error at `field` if given, else at the table for `key`.
fn located(t: &Table<'_>, field: Option<&Field<'_>>, key: &str, message: &str) -> SceneError {
    match field {
        Some(f) => f.error(message),
        None => t.error(key, message.to_string()),
    }
}

/// The `overlay_*` keys (`overlay_force_arrow`, `overlay_contact_arrows`, `overlay_time`,
/// `overlay_force_trace`) and the arrow scale `force_arrow_m_per_n`.
fn read_overlays(t: &mut Table<'_>, spec: &mut VideoSpec) -> Result<()> {
    spec.overlay_force_arrow = flag(t, "overlay_force_arrow", spec.overlay_force_arrow)?;
    spec.force_arrow_m_per_n = number_or(
        t,
        "force_arrow_m_per_n",
        ranges::FORCE_ARROW_M_PER_N,
        spec.force_arrow_m_per_n,
    )?;
    spec.overlay_contact_arrows = flag(t, "overlay_contact_arrows", spec.overlay_contact_arrows)?;
    spec.overlay_time = flag(t, "overlay_time", spec.overlay_time)?;
    spec.overlay_force_trace = flag(t, "overlay_force_trace", spec.overlay_force_trace)?;
    Ok(())
}

fn flag(t: &mut Table<'_>, key: &'static str, default: bool) -> Result<bool> {
    opt_or(t, key, Field::boolean, default)
}

/// `read` applied to `key` if present, else `default`.
fn opt_or<'a, T>(
    t: &mut Table<'a>,
    key: &'static str,
    read: impl FnOnce(&Field<'a>) -> Result<T>,
    default: T,
) -> Result<T> {
    Ok(t.opt_with(key, read)?.unwrap_or(default))
}

fn number_or(t: &mut Table<'_>, key: &'static str, bounds: Bounds, default: f64) -> Result<f64> {
    opt_or(t, key, |f| f.number_in(bounds), default)
}

/// An even image side within [`VIDEO_SIDE_PX`] (H.264 needs even sizes).
fn side_px(f: &Field<'_>) -> Result<u32> {
    let v = f.u64()?;
    let (min, max) = VIDEO_SIDE_PX;
    if !(u64::from(min)..=u64::from(max)).contains(&v) {
        return Err(f.error(format!("{v} is out of range: must be ≥ {min} and ≤ {max}")));
    }
    if v % 2 != 0 {
        return Err(f.error(format!("{v} is odd: H.264 video needs an even size")));
    }
    Ok(v as u32)
}

/// 1 or 4.
fn msaa(f: &Field<'_>) -> Result<u32> {
    match f.u64()? {
        1 => Ok(1),
        4 => Ok(4),
        v => Err(f.error(format!("{v} is not supported: must be 1 or 4"))),
    }
}

/// Four numbers in 0…1.
fn unit_fixed(f: &Field<'_>) -> Result<[f64; 4]> {
    f.fixed(Bounds::NON_NEGATIVE.at_most(1.0))
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}
