//! Host implementations of the routines of Fig. 3, for `forcelab bench routines`: each runs once
//! on the current state of a 6-DOF arm (the DD Arm II) and leaves its torques in
//! [`RoutineKernels::torques`]. Names match the [`crate::processor::CostTable`] rows;
//! everything is allocation-free after [`RoutineKernels::new`].

use crate::error::DeviceError;
use crate::force_torque::{default_mounting, Calibration, Sgtoft, SgtoftConfig};
use forcelab_model::{Dynamics, RobotModel};
use nalgebra::{DMatrix, Isometry3, Matrix6, UnitQuaternion, Vector6};

/// Degrees of freedom the kernels are written for (fixed-size 6×6 Jacobian and LU).
const DOF: usize = 6;

/// One routine of Fig. 3.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Routine {
    /// Sine and cosine of all 6 joints.
    Sincos,
    /// 8 gauges → 6 forces/torques (§5.3, eq. 28–33).
    Sgtoft,
    /// Newton–Euler inverse dynamics (eq. 13).
    Invdynamics,
    /// Gravity compensation (eq. 9).
    Gravcomp,
    /// Forward kinematics and Jacobian (eq. 17, 19).
    Fkj,
    /// Forward kinematics, Jacobian and its inverse (LU of the 6×6).
    Fkjij,
    /// Joint PD (eq. 23 without the integral).
    Pd,
    /// Joint PID (eq. 23).
    Pid,
    /// Joint PD with gravity compensation (eq. 23, 9).
    Pdg,
    /// Cartesian PD, first-order impedance (eq. 25), with sincos and fkj.
    X,
    /// `x` plus gravity compensation (eq. 25, 9).
    Xg,
    /// `xg` plus sgtoft and hybrid proportional force control (eq. 25, 9, 14, 1).
    Xfg,
    /// Resolved acceleration with inverse dynamics and hybrid force control (eq. 26, 13–15, 1).
    Xfct,
    /// Steady-state impedance control (eq. 22).
    Imp,
    /// Second-order impedance control with dynamics (eq. 20).
    Impct,
    /// Joint angles from the joint controllers: 16-bit resolver quantisation.
    From320s,
    /// Torque-limit check before sending the commands.
    To320s,
}

impl Routine {
    /// Every routine, in the order of Fig. 3.
    pub const ALL: [Routine; 17] = [
        Self::Sincos,
        Self::Sgtoft,
        Self::Invdynamics,
        Self::Gravcomp,
        Self::Fkj,
        Self::Fkjij,
        Self::Pd,
        Self::Pid,
        Self::Pdg,
        Self::X,
        Self::Xg,
        Self::Xfg,
        Self::Xfct,
        Self::Imp,
        Self::Impct,
        Self::From320s,
        Self::To320s,
    ];

    /// The cost-table name.
    pub fn name(self) -> &'static str {
        ROUTINE_NAMES[self as usize]
    }

    /// The routine called `name`, or an error listing the names.
    pub fn from_name(name: &str) -> Result<Self, DeviceError> {
        ROUTINE_NAMES
            .iter()
            .position(|n| *n == name)
            .map(|i| Self::ALL[i])
            .ok_or_else(|| DeviceError::UnknownRoutine {
                name: name.to_string(),
                known: ROUTINE_NAMES.join(", "),
            })
    }
}

/// Names of [`Routine::ALL`], matching the cost table.
const ROUTINE_NAMES: [&str; 17] = [
    "sincos",
    "sgtoft",
    "invdynamics",
    "gravcomp",
    "fkj",
    "fkjij",
    "pd",
    "pid",
    "pdg",
    "x",
    "xg",
    "xfg",
    "xfct",
    "imp",
    "impct",
    "from320s",
    "to320s",
];

/// The names of every routine the kernels implement, in the order of Fig. 3.
pub fn all_routine_names() -> &'static [&'static str] {
    &ROUTINE_NAMES
}

/// Gains of the kernels' control laws (plausible DD Arm II values; the bench times them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KernelGains {
    /// Joint position gain K_θ, N·m/rad.
    pub kp_joint: f64,
    /// Joint velocity gain K_ω, N·m·s/rad.
    pub kv_joint: f64,
    /// Joint integral gain K_i, N·m/(rad·s).
    pub ki_joint: f64,
    /// Cartesian position gain K_p (N/m, N·m/rad); also the impedance stiffness K.
    pub kp_cart: f64,
    /// Cartesian velocity gain K_v (N·s/m, N·m·s/rad); also the impedance damping C.
    pub kv_cart: f64,
    /// Proportional force gain K_fp (eq. 1).
    pub kfp: f64,
    /// Impedance inertia scale ΛM⁻¹ (eq. 22), diagonal.
    pub lambda_m_inv: f64,
    /// Control period used by the integral, s.
    pub dt_s: f64,
}

impl Default for KernelGains {
    fn default() -> Self {
        Self {
            kp_joint: 400.0,
            kv_joint: 20.0,
            ki_joint: 50.0,
            kp_cart: 2000.0,
            kv_cart: 50.0,
            kfp: 0.5,
            lambda_m_inv: 1.0,
            dt_s: 1.0 / 300.0,
        }
    }
}

/// The inputs of one tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KernelState {
    /// Measured joint positions, rad.
    pub q: [f64; DOF],
    /// Measured joint rates (eq. 27), rad/s.
    pub qd: [f64; DOF],
    /// Commanded joint positions, rad.
    pub q_c: [f64; DOF],
    /// Commanded joint rates, rad/s.
    pub qd_c: [f64; DOF],
    /// Commanded tcp pose x_c.
    pub x_c: Isometry3<f64>,
    /// Commanded tcp twist ẋ_c (v, ω), world axes.
    pub xd_c: Vector6<f64>,
    /// Commanded tcp acceleration ẍ_c (eq. 26).
    pub xdd_c: Vector6<f64>,
    /// Commanded wrench f_c (eq. 1), world axes.
    pub f_c: Vector6<f64>,
    /// Hybrid selection: 1 on force-controlled axes, 0 on position-controlled ones.
    pub selection: Vector6<f64>,
    /// The latest gauge counts.
    pub gauges: [f64; 8],
}

/// Preallocated workspace that runs the Fig. 3 routines on one model.
#[derive(Debug, Clone)]
pub struct RoutineKernels {
    model: RobotModel,
    dynamics: Dynamics,
    sgtoft: Sgtoft,
    tcp: usize,
    sensor: usize,
    gains: KernelGains,
    /// Inputs; set them with [`RoutineKernels::state_mut`].
    state: KernelState,
    jac_buf: DMatrix<f64>,
    sincos: [(f64, f64); DOF],
    integral: [f64; DOF],
    jac: Matrix6<f64>,
    jac_inv: Matrix6<f64>,
    x_m: Isometry3<f64>,
    world_from_sensor: UnitQuaternion<f64>,
    f_m: Vector6<f64>,
    gravity: [f64; DOF],
    tau: [f64; DOF],
    saturated: usize,
}

impl RoutineKernels {
    /// Kernels for a 6-DOF `model` with tool point `tcp_link` and gauge frame `sensor_link`
    /// (for the DD Arm II: `tcp` and `end_effector`), at q = 0 with the tcp commanded to stay.
    pub fn new(
        model: RobotModel,
        tcp_link: &str,
        sensor_link: &str,
        gains: KernelGains,
    ) -> Result<Self, DeviceError> {
        if model.dof != DOF {
            return Err(DeviceError::LengthMismatch {
                what: "routine kernels: robot dof",
                expected: DOF,
                got: model.dof,
            });
        }
        let link = |name: &str| {
            model
                .link_index(name)
                .ok_or_else(|| DeviceError::MissingLink {
                    robot: model.name.clone(),
                    link: name.to_string(),
                })
        };
        let (tcp, sensor) = (link(tcp_link)?, link(sensor_link)?);
        let mut dynamics = Dynamics::new(&model);
        let poses = dynamics.link_poses(&model, &[0.0; DOF]);
        let (x_m, sensor_pose) = (poses[tcp], poses[sensor]);
        let config = SgtoftConfig {
            sensor_from_tool: sensor_pose.inverse() * x_m,
            ..SgtoftConfig::default()
        };
        let sgtoft = Sgtoft::new(
            &Calibration::lord_15_50(12_000.0, default_mounting())?,
            config,
        )?;
        let state = KernelState {
            q: [0.0; DOF],
            qd: [0.0; DOF],
            q_c: [0.0; DOF],
            qd_c: [0.0; DOF],
            x_c: x_m,
            xd_c: Vector6::zeros(),
            xdd_c: Vector6::zeros(),
            f_c: Vector6::zeros(),
            selection: Vector6::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0),
            gauges: [0.0; 8],
        };
        Ok(Self {
            model,
            dynamics,
            sgtoft,
            tcp,
            sensor,
            gains,
            state,
            jac_buf: DMatrix::zeros(6, DOF),
            sincos: [(0.0, 1.0); DOF],
            integral: [0.0; DOF],
            jac: Matrix6::zeros(),
            jac_inv: Matrix6::identity(),
            x_m,
            world_from_sensor: sensor_pose.rotation,
            f_m: Vector6::zeros(),
            gravity: [0.0; DOF],
            tau: [0.0; DOF],
            saturated: 0,
        })
    }

    /// The inputs, to be set before a run.
    pub fn state_mut(&mut self) -> &mut KernelState {
        &mut self.state
    }

    /// The torques of the last run, N·m.
    pub fn torques(&self) -> &[f64; DOF] {
        &self.tau
    }

    /// The measured wrench of the last `sgtoft` (tcp frame rotated to world axes).
    pub fn measured_wrench(&self) -> &Vector6<f64> {
        &self.f_m
    }

    /// The Jacobian and its inverse of the last `fkj` / `fkjij`.
    pub fn jacobians(&self) -> (&Matrix6<f64>, &Matrix6<f64>) {
        (&self.jac, &self.jac_inv)
    }

    /// The gravity torques of the last `gravcomp`.
    pub fn gravity(&self) -> &[f64; DOF] {
        &self.gravity
    }

    /// The robot model.
    pub fn model(&self) -> &RobotModel {
        &self.model
    }

    /// Runs `routine` once; its torques are in [`RoutineKernels::torques`].
    pub fn run(&mut self, routine: Routine) -> &[f64; DOF] {
        match routine {
            Routine::Sincos => self.sincos(),
            Routine::Sgtoft => self.sgtoft(),
            Routine::Invdynamics => self.invdynamics(&Vector6::zeros()),
            Routine::Gravcomp => self.gravcomp(),
            Routine::Fkj => self.fkj(),
            Routine::Fkjij => self.fkjij(),
            Routine::Pd => self.pd(),
            Routine::Pid => self.pid(),
            Routine::Pdg => self.pdg(),
            Routine::X => self.x(),
            Routine::Xg => self.xg(),
            Routine::Xfg => self.xfg(),
            Routine::Xfct => self.xfct(),
            Routine::Imp => self.imp(),
            Routine::Impct => self.impct(),
            Routine::From320s => self.from320s(),
            Routine::To320s => self.to320s(),
        }
        &self.tau
    }

    fn sincos(&mut self) {
        for (sc, q) in self.sincos.iter_mut().zip(&self.state.q) {
            *sc = q.sin_cos();
        }
    }

    /// Gauges → wrench at the tcp in world axes, weight compensated with the FK rotation.
    fn sgtoft(&mut self) {
        let g = self.model.gravity_m_s2;
        let w = self
            .sgtoft
            .convert(&self.state.gauges, &self.world_from_sensor, &g);
        let r = self.x_m.rotation;
        let (f, t) = (r * w.force_n, r * w.torque_nm);
        self.f_m = Vector6::new(f.x, f.y, f.z, t.x, t.y, t.z);
    }

    /// τ = D(θ)·u + h + g (eq. 13) for joint accelerations `u`.
    fn invdynamics(&mut self, u: &Vector6<f64>) {
        let s = &self.state;
        self.dynamics
            .inverse_dynamics(&self.model, &s.q, &s.qd, u.as_slice(), &mut self.tau);
    }

    /// Gravity torques g(θ) (eq. 9; RNEA at rest rather than −D·J⁻¹·ẍ_g, same vector).
    fn gravcomp(&mut self) {
        self.dynamics
            .gravity_torques(&self.model, &self.state.q, &mut self.gravity);
    }

    /// x_m = F(θ) (eq. 17) and J(θ) (eq. 19) of the tcp.
    fn fkj(&mut self) {
        let poses = self.dynamics.link_poses(&self.model, &self.state.q);
        self.x_m = poses[self.tcp];
        self.world_from_sensor = poses[self.sensor].rotation;
        self.dynamics
            .jacobian(&self.model, &self.state.q, self.tcp, &mut self.jac_buf);
        self.jac.copy_from(&self.jac_buf);
    }

    /// `fkj` and J⁻¹ by LU (identity kept at a singularity).
    fn fkjij(&mut self) {
        self.fkj();
        if let Some(inv) = self.jac.lu().try_inverse() {
            self.jac_inv = inv;
        }
    }

    /// τ = K_θ(θ_c − θ) + K_ω(θ̇_c − θ̇) (eq. 23, no integral).
    fn pd(&mut self) {
        let (s, k) = (&self.state, &self.gains);
        for i in 0..DOF {
            self.tau[i] = k.kp_joint * (s.q_c[i] - s.q[i]) + k.kv_joint * (s.qd_c[i] - s.qd[i]);
        }
    }

    /// eq. 23 with the integral term.
    fn pid(&mut self) {
        self.pd();
        let (s, k) = (&self.state, &self.gains);
        for i in 0..DOF {
            self.integral[i] += (s.q_c[i] - s.q[i]) * k.dt_s;
            self.tau[i] += k.ki_joint * self.integral[i];
        }
    }

    /// eq. 23 plus eq. 9.
    fn pdg(&mut self) {
        self.pd();
        self.gravcomp();
        self.add_gravity();
    }

    /// τ = Jᵀ(K_v Δẋ + K_p Δx) (eq. 25).
    fn x(&mut self) {
        self.sincos();
        self.fkj();
        let f = self.cartesian_pd();
        self.set_jt(&f);
    }

    /// eq. 25 + eq. 9.
    fn xg(&mut self) {
        self.x();
        self.gravcomp();
        self.add_gravity();
    }

    /// Hybrid control: eq. 1 on the selected axes, eq. 25 on the others, plus eq. 9.
    fn xfg(&mut self) {
        self.sincos();
        self.fkj();
        self.sgtoft();
        let f = self.hybrid(&self.cartesian_pd(), &self.force_p());
        self.set_jt(&f);
        self.gravcomp();
        self.add_gravity();
    }

    /// Resolved acceleration (eq. 26) on the free axes through u = J⁻¹(ẍ_u − J̇θ̇) (eq. 15),
    /// τ = D·u + h + g (eq. 13), plus Jᵀ of eq. 1 on the force axes and Jᵀf_m (eq. 14).
    fn xfct(&mut self) {
        self.sincos();
        self.fkjij();
        self.sgtoft();
        let (dx, dxd) = self.cartesian_errors();
        let k = &self.gains;
        let xdd_u = self.state.xdd_c + dxd * k.kv_cart + dx * k.kp_cart;
        let free = Vector6::repeat(1.0) - self.state.selection;
        self.computed_torque(&xdd_u.component_mul(&free));
        let f = self.state.selection.component_mul(&self.force_p()) + self.f_m;
        self.add_jt(&f);
    }

    /// τ = Jᵀ[ΛM⁻¹((CΔẋ + KΔx) − f_m)] + Jᵀf_m + g (eq. 22), diagonal gains.
    fn imp(&mut self) {
        self.sincos();
        self.fkj();
        self.sgtoft();
        let f = (self.cartesian_pd() - self.f_m) * self.gains.lambda_m_inv + self.f_m;
        self.set_jt(&f);
        self.gravcomp();
        self.add_gravity();
    }

    /// τ = D J⁻¹(M⁻¹(CΔẋ + KΔx − f_m) − J̇θ̇) + h + g + Jᵀf_m (eq. 20), M⁻¹ = ΛM⁻¹ gain.
    fn impct(&mut self) {
        self.sincos();
        self.fkjij();
        self.sgtoft();
        let xdd_u = (self.cartesian_pd() - self.f_m) * self.gains.lambda_m_inv;
        self.computed_torque(&xdd_u);
        let f = self.f_m;
        self.add_jt(&f);
    }

    /// Resolver readings: q rounded to 2π/2¹⁶.
    fn from320s(&mut self) {
        let step = std::f64::consts::TAU / 65536.0;
        for q in &mut self.state.q {
            *q = (*q / step).round() * step;
        }
    }

    /// Clips the torques at the joints' effort limits and counts the clipped ones.
    fn to320s(&mut self) {
        self.saturated = 0;
        for (tau, joint) in self.tau.iter_mut().zip(self.model.moving_joints()) {
            let limit = joint.effort_limit;
            self.saturated += usize::from(tau.abs() > limit);
            *tau = tau.clamp(-limit, limit);
        }
    }

    /// Number of torques clipped by the last `to320s`.
    pub fn saturated_joints(&self) -> usize {
        self.saturated
    }

    /// (Δx, Δẋ) of eq. 11–12: position and rotation-vector error, twist error (world axes).
    fn cartesian_errors(&self) -> (Vector6<f64>, Vector6<f64>) {
        let (c, m) = (&self.state.x_c, &self.x_m);
        let dp = c.translation.vector - m.translation.vector;
        let dr = (c.rotation * m.rotation.inverse()).scaled_axis();
        let dx = Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z);
        let xd_m = self.jac * Vector6::from_column_slice(&self.state.qd);
        (dx, self.state.xd_c - xd_m)
    }

    /// K_v Δẋ + K_p Δx (the wrench of eq. 25).
    fn cartesian_pd(&self) -> Vector6<f64> {
        let (dx, dxd) = self.cartesian_errors();
        dxd * self.gains.kv_cart + dx * self.gains.kp_cart
    }

    /// f = f_c + K_fp(f_c − f_m) − K_v ẋ_m (eq. 1).
    fn force_p(&self) -> Vector6<f64> {
        let s = &self.state;
        let xd_m = self.jac * Vector6::from_column_slice(&s.qd);
        s.f_c + (s.f_c - self.f_m) * self.gains.kfp - xd_m * self.gains.kv_cart
    }

    /// S·force + (I − S)·position.
    fn hybrid(&self, position: &Vector6<f64>, force: &Vector6<f64>) -> Vector6<f64> {
        let s = &self.state.selection;
        s.component_mul(force) + (Vector6::repeat(1.0) - s).component_mul(position)
    }

    /// τ = D·J⁻¹(ẍ_u − J̇θ̇) + h + g (eq. 13, 15).
    fn computed_torque(&mut self, xdd_u: &Vector6<f64>) {
        let s = &self.state;
        let jdqd = self.dynamics.jdot_qdot(&self.model, &s.q, &s.qd, self.tcp);
        let u = self.jac_inv * (xdd_u - jdqd);
        self.invdynamics(&u);
    }

    /// τ = Jᵀf.
    fn set_jt(&mut self, f: &Vector6<f64>) {
        self.tau
            .copy_from_slice((self.jac.transpose() * f).as_slice());
    }

    /// τ += Jᵀf.
    fn add_jt(&mut self, f: &Vector6<f64>) {
        let jt = self.jac.transpose() * f;
        for (t, a) in self.tau.iter_mut().zip(jt.iter()) {
            *t += a;
        }
    }

    /// τ += g.
    fn add_gravity(&mut self) {
        for (t, g) in self.tau.iter_mut().zip(&self.gravity) {
            *t += g;
        }
    }
}

#[cfg(test)]
#[path = "routines_tests.rs"]
mod tests;
