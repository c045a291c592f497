//! The processor model at run time: every tick charges the routines the controller runs (as it
//! declared them, plus the scene's), or, when it declared none, the routines standing for the
//! model services it called and the host's `sgtoft`; the budget of the paper's processors is
//! evaluated at the scene's control rate and summarised.

use crate::error::RunError;
use crate::host::ServiceUse;
use forcelab_devices::processor::{Budget, ProcessorModel, TickCharges, M68020_OVERHEAD_US};
use forcelab_scene::{ProcessorSpec, Scene};
use serde::Serialize;

/// One processor in the summary.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ProcessorUse {
    /// Processor name.
    pub name: String,
    /// Mean busy fraction of the control period.
    pub mean_utilisation: f64,
    /// Largest busy fraction over the ticks.
    pub max_utilisation: f64,
}

/// `summary.json` → `processor`.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ProcessorReport {
    /// The processor set.
    pub model: String,
    /// Whether the F/T interrupt load was counted.
    pub force_sensing: bool,
    /// The routines charged at the last tick.
    pub routines: Vec<String>,
    /// The calibrated per-tick work of the 68020 main loop (not given by the paper), µs.
    pub main_loop_overhead_us_calibrated: f64,
    /// Per processor.
    pub processors: Vec<ProcessorUse>,
    /// Ticks at which a processor was saturated.
    pub saturated_ticks: u64,
    /// No tick saturated a processor.
    pub feasible: bool,
    /// Highest control rate at which the heaviest tick still fits, Hz.
    pub max_feasible_rate_hz: f64,
}

/// The per-run accumulator.
pub struct ProcessorAccount {
    model: ProcessorModel,
    name: String,
    rate_hz: f64,
    force_sensing: bool,
    fixed_routines: Vec<String>,
    charges: TickCharges,
    last: (ServiceUse, bool),
    ticks: u64,
    saturated_ticks: u64,
    sum: Vec<f64>,
    max: Vec<f64>,
    max_rate_hz: f64,
}

impl ProcessorAccount {
    /// Starts the account; `declared` are the plugin's routines, `ft_modelled` whether the
    /// strain-gauge sensor (and so its interrupts and `sgtoft`) is on.
    pub fn new(
        scene: &Scene,
        spec: &ProcessorSpec,
        declared: &[String],
        ft_modelled: bool,
    ) -> Result<Self, RunError> {
        let model = ProcessorModel::default();
        let mut fixed_routines: Vec<String> =
            declared.iter().chain(&spec.routines).cloned().collect();
        fixed_routines.dedup();
        for r in &fixed_routines {
            model.costs.cost_us(r).map_err(|e| RunError::Device {
                file: scene.path.clone(),
                source: e,
            })?;
        }
        let n = model.processors.len();
        Ok(Self {
            charges: TickCharges::new(&model.costs),
            model,
            name: spec.model.clone(),
            rate_hz: scene.timing.control_rate_hz,
            force_sensing: spec.force_sensing.unwrap_or(ft_modelled),
            fixed_routines,
            last: (ServiceUse::default(), false),
            ticks: 0,
            saturated_ticks: 0,
            sum: vec![0.0; n],
            max: vec![0.0; n],
            max_rate_hz: f64::INFINITY,
        })
    }

    /// Charges one tick (allocation-free).
    pub fn tick(&mut self, services: ServiceUse, ft_modelled: bool) {
        self.charges.reset();
        // Names were checked at construction or come from the cost table itself.
        for r in &self.fixed_routines {
            let _ = self.charges.charge(r);
        }
        if self.fixed_routines.is_empty() {
            for r in services.routines() {
                let _ = self.charges.charge(r);
            }
            if ft_modelled {
                let _ = self.charges.charge("sgtoft");
            }
            self.last = (services, ft_modelled);
        }
        if let Ok(budget) =
            self.model
                .evaluate_charges(self.rate_hz, &self.charges, self.force_sensing)
        {
            self.add(&budget);
        }
    }

    /// The routines charged at the last tick.
    fn last_routines(&self) -> Vec<String> {
        if !self.fixed_routines.is_empty() {
            return self.fixed_routines.clone();
        }
        let (services, ft) = self.last;
        services
            .routines()
            .chain(ft.then_some("sgtoft"))
            .map(str::to_string)
            .collect()
    }

    fn add(&mut self, budget: &Budget) {
        self.ticks += 1;
        self.saturated_ticks += u64::from(!budget.feasible);
        self.max_rate_hz = self.max_rate_hz.min(budget.max_rate_hz);
        for (i, p) in budget.processors.iter().enumerate() {
            self.sum[i] += p.utilisation;
            self.max[i] = self.max[i].max(p.utilisation);
        }
    }

    /// The summary of the run.
    pub fn report(&self) -> ProcessorReport {
        let ticks = self.ticks.max(1) as f64;
        ProcessorReport {
            model: self.name.clone(),
            force_sensing: self.force_sensing,
            routines: self.last_routines(),
            main_loop_overhead_us_calibrated: M68020_OVERHEAD_US,
            processors: self
                .model
                .processors
                .iter()
                .enumerate()
                .map(|(i, p)| ProcessorUse {
                    name: p.name.clone(),
                    mean_utilisation: self.sum[i] / ticks,
                    max_utilisation: self.max[i],
                })
                .collect(),
            saturated_ticks: self.saturated_ticks,
            feasible: self.saturated_ticks == 0,
            max_feasible_rate_hz: self.max_rate_hz,
        }
    }
}
