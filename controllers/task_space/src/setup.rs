//! The create-time checks every task-space controller makes: joint-torque commands, a tool
//! frame and the host's model services.

use forcelab_sdk::{CommandKind, ControllerError, CreateContext, Model};

/// A create error of `plugin`: "`<plugin>` needs `<what>`".
pub fn requirement(plugin: &str, what: &str) -> ControllerError {
    ControllerError::new(format!("{plugin} needs {what}"))
}

/// The tool link, after checking that the scene's actuators take joint torques.
pub fn tool_link(ctx: &CreateContext<'_>, plugin: &str) -> Result<usize, ControllerError> {
    let robot = ctx.robot();
    if robot.command_kind != CommandKind::JointTorque {
        return Err(requirement(
            plugin,
            "joint-torque commands, but the scene's actuators take joint rates",
        ));
    }
    robot.tool_link.ok_or_else(|| {
        requirement(
            plugin,
            "a tool frame: set `robot.tool_link` (e.g. \"tcp\") in the scene",
        )
    })
}

/// The host's model services; `services` lists those `plugin` calls, for the message.
pub fn model_services(
    ctx: &CreateContext<'_>,
    plugin: &str,
    services: &str,
) -> Result<Model, ControllerError> {
    ctx.model().ok_or_else(|| {
        requirement(
            plugin,
            &format!("the host's model services ({services}), which this host does not offer"),
        )
    })
}
