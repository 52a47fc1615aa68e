//! `ft4cal invert`: parameters whose predicted responses match a target powder.

use crate::cli::{Format, InvertArgs};
use ft4cal::config::Targets;
use ft4cal::doe::factor::parse_range;
use ft4cal::doe::invert::{invert, InvertOptions, Inversion, Target};
use ft4cal::doe::model::Model;
use ft4cal::responses::ResponseKey;
use ft4cal::util::sig;
use serde_json::{json, Map, Value};

pub fn run(a: &InvertArgs) -> anyhow::Result<()> {
    let (doc, text) = compute(a)?;
    match a.format {
        Format::Json => println!("{}", serde_json::to_string_pretty(&doc)?),
        _ => print!("{text}"),
    }
    for f in doc["outside_fitted_range"].as_array().into_iter().flatten() {
        eprintln!("warning: `{}` lies outside the fitted range: the prediction is an extrapolation", f.as_str().unwrap_or(""));
    }
    for r in doc["out_of_reach"].as_array().into_iter().flatten() {
        eprintln!("warning: target `{}` is out of the model's reach within the bounds", r.as_str().unwrap_or(""));
    }
    Ok(())
}

/// The inversion's JSON document and its text rendering.
pub fn compute(a: &InvertArgs) -> anyhow::Result<(Value, String)> {
    let model = Model::load(&a.model)?;
    let targets = Targets::load(&a.targets)?;
    let material = targets.material(&a.targets, &a.material)?;
    let chosen = choose_targets(a, &model, material)?;
    let bounds = bounds(a, &model)?;
    let t0 = std::time::Instant::now();
    let inv = invert(&model, &chosen, &bounds, &InvertOptions { seed: a.seed, ..Default::default() })?;
    let seconds = t0.elapsed().as_secs_f64();
    let doc = document(&a.material, &model, &chosen, &bounds, &inv, seconds);
    Ok((doc, text(&a.material, &model, &chosen, &inv)))
}

fn choose_targets(a: &InvertArgs, model: &Model, material: &ft4cal::config::targets::Material) -> anyhow::Result<Vec<Target>> {
    let mut weights = std::collections::BTreeMap::new();
    for w in &a.weights {
        let (k, v) = w.split_once('=').ok_or_else(|| anyhow::anyhow!("--weight `{w}`: expected KEY=W, e.g. compressibility=2"))?;
        let v: f64 = v.trim().parse().map_err(|_| anyhow::anyhow!("--weight `{w}`: `{v}` is not a number"))?;
        if !(v.is_finite() && v >= 0.0) {
            anyhow::bail!("--weight `{w}`: a weight must be a finite number ≥ 0");
        }
        weights.insert(k.trim().to_string(), v);
    }
    let in_model = |k: &str| model.equation(k).is_some();
    let keys: Vec<String> = match &a.responses {
        Some(list) => {
            for k in list {
                if ResponseKey::parse(k).is_none() {
                    anyhow::bail!("--responses: unknown response `{k}`; accepted: {}", ResponseKey::accepted());
                }
                if !in_model(k) {
                    anyhow::bail!("--responses: the model has no equation for `{k}`");
                }
                if !material.values.contains_key(&ResponseKey::parse(k).unwrap_or(ResponseKey::PreShearStress)) {
                    anyhow::bail!("--responses: material \"{}\" has no target for `{k}`", material.name);
                }
            }
            list.clone()
        }
        None => material.values.keys().map(|k| k.as_str().to_string()).filter(|k| in_model(k)).collect(),
    };
    for k in weights.keys() {
        if !keys.contains(k) {
            anyhow::bail!("--weight {k}: `{k}` is not among the matched responses ({})", keys.join(", "));
        }
    }
    if keys.is_empty() {
        anyhow::bail!(
            "nothing to match: the model has {:?} and material \"{}\" has {:?}",
            model.equations.iter().map(|e| &e.name).collect::<Vec<_>>(),
            material.name,
            material.values.keys().map(|k| k.as_str()).collect::<Vec<_>>()
        );
    }
    Ok(keys
        .iter()
        .map(|k| Target { response: k.clone(), value: material.values[&ResponseKey::parse(k).expect("checked")], weight: *weights.get(k).unwrap_or(&1.0) })
        .collect())
}

fn bounds(a: &InvertArgs, model: &Model) -> anyhow::Result<Vec<(f64, f64)>> {
    let mut b = vec![(-1.0, 1.0); model.factors.len()];
    for s in &a.bounds {
        let (name, lo, hi) = parse_range(s).map_err(|m| anyhow::anyhow!("--bound {m}"))?;
        let i = model
            .factors
            .iter()
            .position(|f| f.name == name)
            .ok_or_else(|| anyhow::anyhow!("--bound {s}: unknown factor `{name}`; factors: {}", model.names().join(", ")))?;
        let f = &model.factors[i];
        b[i] = (f.coded(lo), f.coded(hi));
    }
    Ok(b)
}

fn per_target(chosen: &[Target], values: impl Iterator<Item = Value>) -> Map<String, Value> {
    chosen.iter().map(|t| t.response.clone()).zip(values).collect()
}

fn document(material: &str, model: &Model, chosen: &[Target], bounds: &[(f64, f64)], inv: &Inversion, seconds: f64) -> Value {
    let names = model.names();
    let coded: Map<String, Value> = names.iter().cloned().zip(inv.coded.iter().map(|&x| json!(x))).collect();
    let physical: Map<String, Value> = model.factors.iter().zip(&inv.coded).map(|(f, &x)| (f.name.clone(), json!(f.physical(x)))).collect();
    let jac = |per_unit: bool| -> Map<String, Value> {
        per_target(
            chosen,
            inv.jacobian.iter().map(|row| {
                Value::Object(names.iter().cloned().zip(row.iter().zip(&model.factors).map(|(g, f)| json!(if per_unit { g / f.half_range() } else { *g }))).collect())
            }),
        )
    };
    json!({
        "material": material,
        "coded": coded,
        "physical": physical,
        "predicted": per_target(chosen, inv.predicted.iter().map(|&v| json!(v))),
        "target": per_target(chosen, chosen.iter().map(|t| json!(t.value))),
        "relative_deviation": per_target(chosen, inv.relative_deviation.iter().map(|&v| json!(v))),
        "objective": inv.objective,
        "outside_fitted_range": inv.outside_fitted_range,
        "reachable": per_target(chosen, inv.reachable.iter().map(|&(lo, hi)| json!([lo, hi]))),
        "out_of_reach": inv.out_of_reach,
        "weights": per_target(chosen, chosen.iter().map(|t| json!(t.weight))),
        "bounds_coded": Value::Object(names.iter().cloned().zip(bounds.iter().map(|&(l, h)| json!([l, h]))).collect()),
        "jacobian_coded": jac(false),
        "jacobian_physical": jac(true),
        "search": {"starts_evaluated": inv.starts_evaluated, "starts_polished": inv.starts_polished, "seconds": seconds},
    })
}

fn text(material: &str, model: &Model, chosen: &[Target], inv: &Inversion) -> String {
    let mut s = format!("optimum for \"{material}\" (objective {}):\n", sig(inv.objective, 4));
    for (f, &x) in model.factors.iter().zip(&inv.coded) {
        let flag = if x.abs() > 1.0 + 1e-9 { "  OUTSIDE fitted range" } else { "" };
        s += &format!("  {:<14} {:>12}  (coded {:+.4}){flag}\n", f.name, sig(f.physical(x), 5), x);
    }
    s += &format!("\n  {:<22} {:>10} {:>10} {:>9}  {:>22}\n", "response", "target", "predicted", "rel.dev", "reachable in bounds");
    for (i, t) in chosen.iter().enumerate() {
        let (lo, hi) = inv.reachable[i];
        let reach = if inv.out_of_reach.contains(&t.response) { "  OUT OF REACH" } else { "" };
        s += &format!(
            "  {:<22} {:>10} {:>10} {:>8.2}%  [{:>9}, {:>9}]{reach}\n",
            t.response,
            sig(t.value, 4),
            sig(inv.predicted[i], 4),
            100.0 * inv.relative_deviation[i],
            sig(lo, 4),
            sig(hi, 4)
        );
    }
    s += "\n  local sensitivity dŷ/dx (coded units):\n";
    s += &format!("  {:<22}", "");
    for n in model.names() {
        s += &format!(" {:>10}", n);
    }
    s += "\n";
    for (t, row) in chosen.iter().zip(&inv.jacobian) {
        s += &format!("  {:<22}", t.response);
        for g in row {
            s += &format!(" {:>10}", sig(*g, 3));
        }
        s += "\n";
    }
    s
}
