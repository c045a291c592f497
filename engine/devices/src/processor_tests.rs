use super::*;

fn model() -> ProcessorModel {
    ProcessorModel::default()
}

#[test]
fn first_order_impedance_runs_at_400_hz_without_force_data() {
    let b = model().evaluate(400.0, &["xg"], false).expect("known");
    assert!(b.feasible, "{b:?}");
    assert!((400.0..500.0).contains(&b.max_rate_hz), "{}", b.max_rate_hz);
}

#[test]
fn hybrid_force_control_needs_300_hz() {
    let m = model();
    let at400 = m.evaluate(400.0, &["xfg"], true).expect("known");
    let at300 = m.evaluate(300.0, &["xfg"], true).expect("known");
    assert!(
        !at400.feasible && at400.processors[0].saturated,
        "{at400:?}"
    );
    assert!(at300.feasible, "{at300:?}");
    assert!(
        (300.0..400.0).contains(&at300.max_rate_hz),
        "{}",
        at300.max_rate_hz
    );
}

#[test]
fn interrupts_take_at_least_a_quarter_of_the_68020() {
    let m = model();
    let irq = m.processors[0]
        .interrupts
        .expect("68020 services the sensor");
    let share = irq.us_per_s() / 1e6;
    assert!((share - 0.26624).abs() < 1e-12 && share >= 0.25, "{share}");
    let on = m.evaluate(300.0, &["xg"], true).expect("known");
    let off = m.evaluate(300.0, &["xg"], false).expect("known");
    let extra = on.processors[0].utilisation - off.processors[0].utilisation;
    assert!((extra - share).abs() < 1e-12, "{extra}");
}

#[test]
fn max_rate_is_the_feasibility_boundary() {
    let m = model();
    for (routines, force) in [
        (&["xg"][..], false),
        (&["xfg"][..], true),
        (&["impct", "sgtoft"][..], true),
    ] {
        let r = m
            .evaluate(100.0, routines, force)
            .expect("known")
            .max_rate_hz;
        let below = m
            .evaluate(r * (1.0 - 1e-9), routines, force)
            .expect("known");
        let above = m
            .evaluate(r * (1.0 + 1e-9), routines, force)
            .expect("known");
        assert!(below.feasible && !above.feasible, "{routines:?}: {r} Hz");
    }
}

#[test]
fn unknown_routine_is_named_with_the_table() {
    let err = model()
        .evaluate(300.0, &["xg", "warp"], false)
        .expect_err("unknown");
    let msg = err.to_string();
    assert!(
        msg.contains("`warp`") && msg.contains("xfct") && msg.contains("to320s"),
        "{msg}"
    );
}

#[test]
fn table_holds_fig_3() {
    let t = CostTable::default();
    assert_eq!(t.rows.len(), 17);
    assert_eq!(t.cost_us("xfct").expect("row"), 1261.0);
    assert_eq!(t.cost_us("from320s").expect("row"), 63.0);
    assert_eq!(MC3200_BASIC_OPERATIONS.len(), 22);
}

#[test]
fn tick_charges_accumulate_and_reset() {
    let m = model();
    let mut c = TickCharges::new(&m.costs);
    c.charge("xfg").expect("row");
    c.charge("sgtoft").expect("row");
    assert_eq!(c.total_us(), 638.0);
    let direct = m.evaluate(300.0, &["xfg", "sgtoft"], true).expect("known");
    assert_eq!(m.evaluate_charges(300.0, &c, true).expect("ok"), direct);
    assert!(c.charge("nope").is_err());
    c.reset();
    assert_eq!(c.total_us(), 0.0);
    assert!(c.counts().iter().all(|&n| n == 0));
}
