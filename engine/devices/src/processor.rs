//! The processor model: how long a control tick takes on the paper's two boards, and whether a
//! control rate fits (Volpe & Khosla §5.2–5.5, Fig. 2–4).
//!
//! Per tick at rate r (available time 10⁶/r µs per processor):
//! - a **Compute** processor (the Mercury MC3200) runs `from320s()`, the tick's routines and
//!   `to320s()` (Fig. 3 costs) plus its own overhead;
//! - a **MainLoop** processor (the Ironics M68020) does its own work (transfers, logging,
//!   triggering: its overhead), waits while the Compute processors run (segment D of Fig. 4),
//!   and, when force sensing is on, services the Lord sensor's interrupts: (20 + 60) µs for each
//!   of 8 × 416 = 3328 gauge values a second, 26.6 % of the processor (the paper: "at least 25 %";
//!   its "8 × 414" is a misprint for 8 × 416 = 3328).
//!
//! A processor is saturated when its busy time exceeds the period. The highest feasible rate
//! solves busy(r) = 10⁶/r: r_max = (10⁶ − I)/b per processor, with b its per-tick time and I its
//! interrupt time per second, minimised over processors.
//!
//! # The calibrated M68020 overhead
//! The paper gives no figure for the 68020's own per-tick work, so it is calibrated to the
//! paper's rate claim (§5.5): `xg` (first-order impedance / Cartesian PD with gravity, eq. 25+9)
//! runs at 400 Hz without force data, `xfg` (the same in a hybrid framework with force sensing,
//! sgtoft and eq. 1) does not fit at 400 Hz but fits at 300 Hz. With the MC3200 doing
//! 63 + 382 + 48 = 493 µs (`xg`) or 63 + 578 + 48 = 689 µs (`xfg`) and 266 240 µs/s of
//! interrupts, an overhead O gives r_max(xg) = 10⁶/(O + 493) and
//! r_max(xfg) = 733 760/(O + 689). Asking r_max(xg) ∈ [400, 500) and r_max(xfg) ∈ [300, 400):
//! O ∈ (1507, 2007] ∩ (1145.4, 1756.9] = **(1507, 1756.9] µs**. The default
//! [`M68020_OVERHEAD_US`] = 1630 µs sits mid-interval: r_max(xg) = 471 Hz, r_max(xfg) = 316 Hz.

use crate::error::{positive, DeviceError};

/// Calibrated M68020 per-tick overhead, µs (admissible interval (1507, 1756.9], see module docs).
pub const M68020_OVERHEAD_US: f64 = 1630.0;

/// One row of the routine cost table (Fig. 3).
#[derive(Debug, Clone, PartialEq)]
pub struct CostRow {
    /// Routine name without parentheses, e.g. `xfg`.
    pub name: String,
    /// Execution time, µs.
    pub cost_us: f64,
    /// What the routine does.
    pub description: String,
    /// The paper's equations it implements.
    pub equations: String,
}

/// Routine execution times on the Compute processor.
#[derive(Debug, Clone, PartialEq)]
pub struct CostTable {
    /// The rows.
    pub rows: Vec<CostRow>,
}

/// Fig. 3 of Volpe & Khosla: routine times on the MC3200, µs.
const MC3200_ROUTINES: [(&str, f64, &str, &str); 17] = [
    (
        "sincos",
        72.0,
        "Obtain sine and cosine for all 6 arm joints.",
        "",
    ),
    (
        "sgtoft",
        60.0,
        "Change 8 strain gauge values to 6 forces/torques.",
        "",
    ),
    (
        "invdynamics",
        714.0,
        "Newton-Euler customized inverse dynamics.",
        "13",
    ),
    (
        "gravcomp",
        130.0,
        "Gravity compensation. Special case of above.",
        "9",
    ),
    ("fkj", 43.0, "Forward kinematics and Jacobian.", "17, 19"),
    (
        "fkjij",
        151.0,
        "Forward kinematics, Jacobian, and inverse Jacobian.",
        "17, 19",
    ),
    ("pd", 25.0, "Joint space PD control.", "23"),
    ("pid", 35.0, "Joint space PID control.", "23"),
    (
        "pdg",
        160.0,
        "Joint space PD control with gravity compensation.",
        "23, 9",
    ),
    (
        "x",
        236.0,
        "Cartesian PD control. Includes fkj(), sincos().",
        "25",
    ),
    ("xg", 382.0, "Addition of gravcomp().", "25, 9"),
    (
        "xfg",
        578.0,
        "Addition of hybrid force control and sgtoft().",
        "25, 9, 14, 1-6",
    ),
    (
        "xfct",
        1261.0,
        "Replacement of gravcomp() with invdynamics().",
        "26, 13-15, 1-6",
    ),
    (
        "imp",
        550.0,
        "Steady-state impedance control. Similar to xfg()",
        "22, 9",
    ),
    (
        "impct",
        1200.0,
        "Impedance control with dynamics. Similar to xfct()",
        "20",
    ),
    (
        "from320s",
        63.0,
        "Obtain joint angles from joint controllers.",
        "",
    ),
    (
        "to320s",
        48.0,
        "Check torque limits and send out commanded values.",
        "",
    ),
];

/// One basic operation of Fig. 2: its MC3200 time and the variable types it was timed with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BasicOperation {
    /// The C statement.
    pub operation: &'static str,
    /// Time, µs.
    pub time_us: f64,
    /// Variable types / conditions.
    pub note: &'static str,
}

/// Fig. 2 of Volpe & Khosla: basic-operation times on the MC3200 (documentation; not used by
/// the budget, which works at the routine level of Fig. 3).
pub const MC3200_BASIC_OPERATIONS: [BasicOperation; 22] = [
    op("for(i=0;i<N;i++)", 0.80, "per iteration"),
    op("a = b;", 0.41, "float a, b;"),
    op("i = j;", 0.53, "int i, j;"),
    op("a + b;", 0.50, "float a, b;"),
    op("a - b;", 0.50, "float a, b;"),
    op("a * b;", 0.50, "float a, b;"),
    op("a / b;", 2.30, "float a, b;"),
    op(
        "a * b; e + f;",
        0.82,
        "local floats, parallel processing capability",
    ),
    op("c[j];", 0.41, "float c[N]; extern int j;"),
    op("c[j];", 0.20, "float c[N]; int j;"),
    op("d[j][k];", 0.61, "float d[N][M]; extern int j, k;"),
    op("d[j][k];", 0.53, "float d[N][M]; extern int j; int k;"),
    op("d[j][k];", 0.51, "float d[M][N]; extern int k; int j;"),
    op("d[j][k];", 0.50, "float d[M][N]; int j, k;"),
    op(
        "c[j] = d[j][k] * g[k];",
        30.00,
        "global variables; j, k < 3",
    ),
    op("c[j] = d[j][k] * g[k];", 11.80, "math library call"),
    op(
        "c[j] = d[j][k] * g[k];",
        7.60,
        "subroutine with complete expansion",
    ),
    op(
        "c[j] = d[j][k] * g[k];",
        6.60,
        "complete expansion, local variables",
    ),
    op("sin(a);", 5.30, "float a;"),
    op("cos(a);", 5.50, "float a;"),
    op("a = (float)i;", 5.20, "float a; int i;"),
    op("i = (int)a;", 5.60, "float a; int i;"),
];

/// Builds a [`BasicOperation`].
const fn op(operation: &'static str, time_us: f64, note: &'static str) -> BasicOperation {
    BasicOperation {
        operation,
        time_us,
        note,
    }
}

impl Default for CostTable {
    /// The MC3200 table of Fig. 3.
    fn default() -> Self {
        let rows = MC3200_ROUTINES
            .iter()
            .map(|&(name, cost_us, description, equations)| CostRow {
                name: name.to_string(),
                cost_us,
                description: description.to_string(),
                equations: equations.to_string(),
            })
            .collect();
        Self { rows }
    }
}

impl CostTable {
    /// Row index of routine `name`, or an error naming it and listing the table.
    pub fn index(&self, name: &str) -> Result<usize, DeviceError> {
        self.rows
            .iter()
            .position(|r| r.name == name)
            .ok_or_else(|| DeviceError::UnknownRoutine {
                name: name.to_string(),
                known: self.names().collect::<Vec<_>>().join(", "),
            })
    }

    /// Cost of routine `name`, µs.
    pub fn cost_us(&self, name: &str) -> Result<f64, DeviceError> {
        Ok(self.rows[self.index(name)?].cost_us)
    }

    /// The routine names in table order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.rows.iter().map(|r| r.name.as_str())
    }
}

/// What a processor does each tick.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// Runs the loop: its own work, waits for the Compute processors.
    MainLoop,
    /// Runs from320s, the tick's routines and to320s.
    Compute,
}

/// An interrupt source serviced by a processor while force sensing is on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InterruptLoad {
    /// Handler time per event, µs (20).
    pub handler_us: f64,
    /// Entry/exit overhead per event, µs (60).
    pub overhead_us: f64,
    /// Events per second (8 gauges × 416 Hz = 3328).
    pub events_per_s: f64,
}

impl InterruptLoad {
    /// Interrupt time per second of wall time, µs/s.
    pub fn us_per_s(&self) -> f64 {
        (self.handler_us + self.overhead_us) * self.events_per_s
    }
}

/// One processor.
#[derive(Debug, Clone, PartialEq)]
pub struct ProcessorSpec {
    /// Board name.
    pub name: String,
    /// What it does per tick.
    pub role: Role,
    /// Its own per-tick work, µs.
    pub overhead_us_per_tick: f64,
    /// The overhead is a calibrated value, not a published one.
    pub overhead_is_calibrated: bool,
    /// Force-sensor interrupt load, if it services one.
    pub interrupts: Option<InterruptLoad>,
}

/// One processor's share of a tick.
#[derive(Debug, Clone, PartialEq)]
pub struct ProcessorBudget {
    /// Board name.
    pub name: String,
    /// Busy time per tick, µs (interrupts included).
    pub busy_us_per_tick: f64,
    /// The period, µs.
    pub available_us_per_tick: f64,
    /// busy / available.
    pub utilisation: f64,
    /// busy > available.
    pub saturated: bool,
}

/// The result of [`ProcessorModel::evaluate`].
#[derive(Debug, Clone, PartialEq)]
pub struct Budget {
    /// Per processor, in model order.
    pub processors: Vec<ProcessorBudget>,
    /// No processor is saturated.
    pub feasible: bool,
    /// Highest rate at which the same work fits, Hz.
    pub max_rate_hz: f64,
}

/// The processor set a scene's `[processor] model` names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ProcessorSet {
    /// `"cmu_dd_arm_ii"`: the Mercury MC3200 and the Ironics M68020 of the paper.
    #[default]
    CmuDdArmII,
}

impl ProcessorSet {
    /// Every set, in documentation order.
    pub const ALL: [ProcessorSet; 1] = [ProcessorSet::CmuDdArmII];

    /// The name used in scenes and in `summary.json`.
    pub fn name(self) -> &'static str {
        match self {
            Self::CmuDdArmII => "cmu_dd_arm_ii",
        }
    }

    /// The set called `name`, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.name() == name)
    }

    /// The processors and costs of this set.
    pub fn model(self) -> ProcessorModel {
        match self {
            Self::CmuDdArmII => ProcessorModel::default(),
        }
    }
}

/// `[processor]` of a scene: which processors a run is budgeted on and what each tick charges.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ProcessorConfig {
    /// `model`: the processor set (`"cmu_dd_arm_ii"`).
    pub model: ProcessorSet,
    /// `routines`: routines charged every tick besides what the plugin declares and the
    /// services charge; each must be in the set's cost table.
    pub routines: Vec<String>,
    /// `force_sensing`: whether the F/T interrupt load applies; `None` = when a force sensor
    /// model is on.
    pub force_sensing: Option<bool>,
}

impl ProcessorConfig {
    /// Checks that every routine is in the cost table ([`DeviceError::UnknownRoutine`]).
    pub fn validate(&self) -> Result<(), DeviceError> {
        let costs = self.model.model().costs;
        self.routines
            .iter()
            .try_for_each(|r| costs.index(r).map(drop))
    }
}

/// The processors and the routine costs.
#[derive(Debug, Clone, PartialEq)]
pub struct ProcessorModel {
    /// The processors.
    pub processors: Vec<ProcessorSpec>,
    /// Costs of the routines on the Compute processors.
    pub costs: CostTable,
}

impl Default for ProcessorModel {
    /// The paper's pair: the Ironics M68020 (main loop, calibrated overhead, Lord interrupts) and
    /// the Mercury MC3200 (compute, Fig. 3 costs).
    fn default() -> Self {
        Self {
            processors: vec![
                ProcessorSpec {
                    name: "Ironics M68020".to_string(),
                    role: Role::MainLoop,
                    overhead_us_per_tick: M68020_OVERHEAD_US,
                    overhead_is_calibrated: true,
                    interrupts: Some(InterruptLoad {
                        handler_us: 20.0,
                        overhead_us: 60.0,
                        events_per_s: 8.0 * 416.0,
                    }),
                },
                ProcessorSpec {
                    name: "Mercury MC3200".to_string(),
                    role: Role::Compute,
                    overhead_us_per_tick: 0.0,
                    overhead_is_calibrated: false,
                    interrupts: None,
                },
            ],
            costs: CostTable::default(),
        }
    }
}

impl ProcessorModel {
    /// The budget of running `routines` every tick at `rate_hz`, with or without force sensing.
    pub fn evaluate(
        &self,
        rate_hz: f64,
        routines: &[&str],
        force_sensing: bool,
    ) -> Result<Budget, DeviceError> {
        let mut routine_us = 0.0;
        for r in routines {
            routine_us += self.costs.cost_us(r)?;
        }
        self.evaluate_us(rate_hz, routine_us, force_sensing)
    }

    /// The budget for the routines charged in `charges` during one tick.
    pub fn evaluate_charges(
        &self,
        rate_hz: f64,
        charges: &TickCharges,
        force_sensing: bool,
    ) -> Result<Budget, DeviceError> {
        self.evaluate_us(rate_hz, charges.total_us(), force_sensing)
    }

    /// The budget for `routine_us` of routines per tick on the Compute processors.
    pub fn evaluate_us(
        &self,
        rate_hz: f64,
        routine_us: f64,
        force_sensing: bool,
    ) -> Result<Budget, DeviceError> {
        positive("processor", "rate_hz", rate_hz)?;
        let io = self.costs.cost_us("from320s")? + self.costs.cost_us("to320s")?;
        let compute: f64 = self
            .processors
            .iter()
            .filter(|p| p.role == Role::Compute)
            .map(|p| p.overhead_us_per_tick + io + routine_us)
            .sum();
        let available = 1e6 / rate_hz;
        let mut max_rate_hz = f64::INFINITY;
        let mut processors = Vec::with_capacity(self.processors.len());
        for p in &self.processors {
            let per_tick = match p.role {
                Role::Compute => p.overhead_us_per_tick + io + routine_us,
                Role::MainLoop => p.overhead_us_per_tick + compute,
            };
            let irq = p
                .interrupts
                .filter(|_| force_sensing)
                .map_or(0.0, |i| i.us_per_s());
            max_rate_hz = max_rate_hz.min(rate_limit(per_tick, irq));
            let busy = per_tick + irq / rate_hz;
            processors.push(ProcessorBudget {
                name: p.name.clone(),
                busy_us_per_tick: busy,
                available_us_per_tick: available,
                utilisation: busy / available,
                saturated: busy > available,
            });
        }
        let feasible = processors.iter().all(|p| !p.saturated);
        Ok(Budget {
            processors,
            feasible,
            max_rate_hz,
        })
    }
}

/// Highest rate with per_tick·r + irq ≤ 10⁶ (µs and µs/s), Hz.
fn rate_limit(per_tick_us: f64, irq_us_per_s: f64) -> f64 {
    let spare = (1e6 - irq_us_per_s).max(0.0);
    if per_tick_us > 0.0 {
        spare / per_tick_us
    } else if spare > 0.0 {
        f64::INFINITY
    } else {
        0.0
    }
}

/// The routines charged during one tick, filled by the runtime as host services are called;
/// allocation-free after construction.
#[derive(Debug, Clone, PartialEq)]
pub struct TickCharges {
    table: CostTable,
    counts: Vec<u32>,
    total_us: f64,
}

impl TickCharges {
    /// An empty tick for `table`.
    pub fn new(table: &CostTable) -> Self {
        Self {
            table: table.clone(),
            counts: vec![0; table.rows.len()],
            total_us: 0.0,
        }
    }

    /// Charges one run of `routine`; returns its cost, µs. (The error path allocates.)
    pub fn charge(&mut self, routine: &str) -> Result<f64, DeviceError> {
        let i = self.table.index(routine)?;
        Ok(self.charge_row(i))
    }

    /// Charges one run of the routine in row `row` of the table (from [`CostTable::index`]);
    /// returns its cost, µs (0 for a row the table does not have).
    pub fn charge_row(&mut self, row: usize) -> f64 {
        let (Some(count), Some(entry)) = (self.counts.get_mut(row), self.table.rows.get(row))
        else {
            return 0.0;
        };
        *count += 1;
        self.total_us += entry.cost_us;
        entry.cost_us
    }

    /// Total charged this tick, µs.
    pub fn total_us(&self) -> f64 {
        self.total_us
    }

    /// How often each table row was charged this tick, in table order.
    pub fn counts(&self) -> &[u32] {
        &self.counts
    }

    /// Starts a new tick.
    pub fn reset(&mut self) {
        self.counts.fill(0);
        self.total_us = 0.0;
    }
}

#[cfg(test)]
#[path = "processor_tests.rs"]
mod tests;
