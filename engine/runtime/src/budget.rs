//! The processor model at run time: every tick charges the routines the controller runs (as it
//! declared them, plus the scene's), or, when it declared none, the routines standing for the
//! model services it called and the host's `sgtoft`; the budget of the paper's processors is
//! evaluated at the scene's control rate and summarised.

use crate::error::RunError;
use forcelab_devices::processor::{
    Budget, ProcessorConfig, ProcessorModel, ProcessorSet, TickCharges, M68020_OVERHEAD_US,
};
use forcelab_host::ServiceUse;
use forcelab_metrics::{ProcessorReport, ProcessorUse};

/// The routine the host's `sgtoft` conversion is charged as.
const SGTOFT: &str = "sgtoft";

/// The per-run accumulator.
pub struct ProcessorAccount {
    model: ProcessorModel,
    set: ProcessorSet,
    rate_hz: f64,
    force_sensing: bool,
    fixed_routines: Vec<String>,
    /// Cost-table rows of `fixed_routines`.
    fixed_rows: Vec<usize>,
    /// Cost-table rows of [`ServiceUse::ROUTINES`].
    service_rows: [usize; 3],
    /// Cost-table row of `sgtoft`.
    sgtoft_row: usize,
    charges: TickCharges,
    last: (ServiceUse, bool),
    ticks: u64,
    saturated_ticks: u64,
    sum: Vec<f64>,
    max: Vec<f64>,
    max_rate_hz: f64,
}

impl ProcessorAccount {
    /// Starts the account for the scene's `[processor]` at `rate_hz`; `declared` are the
    /// plugin's routines (an unknown one is an error), `ft_modelled` whether the strain-gauge
    /// sensor (and so its interrupts and `sgtoft`) is on.
    pub fn new(
        config: &ProcessorConfig,
        rate_hz: f64,
        declared: &[String],
        ft_modelled: bool,
    ) -> Result<Self, RunError> {
        let model = config.model.model();
        let mut fixed_routines: Vec<String> =
            declared.iter().chain(&config.routines).cloned().collect();
        fixed_routines.dedup();
        let row = |name: &str| model.costs.index(name);
        let fixed_rows = fixed_routines
            .iter()
            .map(|r| row(r))
            .collect::<Result<Vec<_>, _>>()?;
        let [fkj, gravcomp, invdynamics] = ServiceUse::ROUTINES;
        let service_rows = [row(fkj)?, row(gravcomp)?, row(invdynamics)?];
        let sgtoft_row = row(SGTOFT)?;
        let force_sensing = config.force_sensing.unwrap_or(ft_modelled);
        // The budget of an empty tick: an error of the model shows here, before the run.
        model.evaluate_us(rate_hz, 0.0, force_sensing)?;
        let n = model.processors.len();
        Ok(Self {
            charges: TickCharges::new(&model.costs),
            model,
            set: config.model,
            rate_hz,
            force_sensing,
            fixed_routines,
            fixed_rows,
            service_rows,
            sgtoft_row,
            last: (ServiceUse::default(), false),
            ticks: 0,
            saturated_ticks: 0,
            sum: vec![0.0; n],
            max: vec![0.0; n],
            max_rate_hz: f64::INFINITY,
        })
    }

    /// Charges one tick (allocation-free).
    pub fn tick(&mut self, services: ServiceUse, ft_modelled: bool) -> Result<(), RunError> {
        self.charges.reset();
        for row in &self.fixed_rows {
            self.charges.charge_row(*row);
        }
        if self.fixed_rows.is_empty() {
            for (row, used) in self.service_rows.iter().zip(services.used()) {
                if used {
                    self.charges.charge_row(*row);
                }
            }
            if ft_modelled {
                self.charges.charge_row(self.sgtoft_row);
            }
            self.last = (services, ft_modelled);
        }
        let budget =
            self.model
                .evaluate_charges(self.rate_hz, &self.charges, self.force_sensing)?;
        self.add(&budget);
        Ok(())
    }

    /// The routines charged at the last tick.
    fn last_routines(&self) -> Vec<String> {
        if !self.fixed_routines.is_empty() {
            return self.fixed_routines.clone();
        }
        let (services, ft) = self.last;
        services
            .routines()
            .chain(ft.then_some(SGTOFT))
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
            model: self.set.name().to_string(),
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
