//! `ft4cal invert`: parameters whose predicted responses match a target powder.

use crate::cli::{Format, InvertArgs};
use ft4cal::config::Targets;
use ft4cal::doe::factor::parse_range;
use ft4cal::doe::invert::{invert, InvertOptions, Inversion, Target};
use ft4cal::doe::model::{Model, ModelFile};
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
    let raw: ModelFile = ft4cal::config::load_json(&a.model)?;
    let model = Model::from_file(&a.model, &raw)?;
    let targets = Targets::load(&a.targets)?;
    let material = targets.material(&a.targets, &a.material)?;
    let chosen = choose_targets(a, &model, material)?;
    let bounds = bounds(a, &model)?;
    let t0 = std::time::Instant::now();
    let inv = invert(&model, &chosen, &bounds, &InvertOptions { seed: a.seed, ..Default::default() })?;
    let seconds = t0.elapsed().as_secs_f64();
    let mut doc = document(&a.material, &model, &chosen, &bounds, &inv, seconds);
    let cautions = fit_cautions(&raw, &chosen);
    for c in &cautions {
        eprintln!("warning: {c}");
    }
    doc["fit_cautions"] = json!(cautions);
    Ok((doc, text(&a.material, &model, &chosen, &bounds, &inv)))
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
            let mut uniq: Vec<String> = Vec::new();
            for k in list {
                if !uniq.contains(k) {
                    uniq.push(k.clone());
                }
            }
            if let Some(k) = uniq.iter().find(|k| material.values.get(&ResponseKey::parse(k).expect("checked")) == Some(&0.0)) {
                anyhow::bail!("--responses: the target of `{k}` is 0, which a relative objective ((ŷ − t)/t) cannot use; leave `{k}` out of --responses");
            }
            uniq
        }
        None => {
            let mut keys = Vec::new();
            for (k, v) in &material.values {
                if !in_model(k.as_str()) {
                    continue;
                }
                if *v == 0.0 {
                    eprintln!("warning: `{k}` is left out: its target is 0 and the objective is relative ((ŷ − t)/t)");
                    continue;
                }
                keys.push(k.as_str().to_string());
            }
            keys
        }
    };
    for k in weights.keys() {
        if !keys.contains(k) {
            anyhow::bail!("--weight {k}: `{k}` is not among the matched responses ({})", keys.join(", "));
        }
    }
    if !keys.is_empty() && keys.iter().all(|k| weights.get(k) == Some(&0.0)) {
        anyhow::bail!("--weight: every matched response has weight 0, so any parameters would do; give at least one a positive weight");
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

/// Warnings about the fits behind the matched responses, from the `fit`
/// details that `ft4cal fit` writes into the model file (a hand-written model
/// has none): an equation resting on aliased effects or without residual
/// degrees of freedom predicts poorly away from its runs.
fn fit_cautions(raw: &ModelFile, chosen: &[Target]) -> Vec<String> {
    let mut out = Vec::new();
    for r in raw.responses.iter().filter(|r| chosen.iter().any(|t| t.response == r.name)) {
        let Some(fit) = &r.fit else { continue };
        let runs = fit["runs_used"].as_array().map_or(0, |a| a.len());
        let terms = r.terms.len();
        let aliased: Vec<String> = fit["aliases"]
            .as_array()
            .into_iter()
            .flatten()
            .map(|g| format!("{} = {}", g["term"].as_str().unwrap_or("?"), g["aliases"].as_array().into_iter().flatten().filter_map(Value::as_str).collect::<Vec<_>>().join(" = ")))
            .collect();
        if runs <= terms {
            out.push(format!("`{}` was fitted on {runs} run(s) for {terms} coefficient(s): no residual degrees of freedom, so its prediction cannot be checked", r.name));
        }
        if !aliased.is_empty() {
            out.push(format!("`{}` has aliased effects ({}): its coefficients are confounded", r.name, aliased.join("; ")));
        }
    }
    out
}

/// Widest extrapolation `--bound` accepts, in coded units.
const MAX_CODED: f64 = 3.0;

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
        let (cl, ch) = (f.coded(lo), f.coded(hi));
        if cl < -MAX_CODED || ch > MAX_CODED {
            anyhow::bail!(
                "--bound {s}: reaches coded {cl:.2} … {ch:.2}; at most ±{MAX_CODED} (the fitted range {} … {} plus its width on each side) — a response equation says nothing that far out",
                sig(f.low, 4),
                sig(f.high, 4)
            );
        }
        if f.low > 0.0 && lo <= 0.0 {
            anyhow::bail!("--bound {s}: `{name}` was fitted on positive values ({} … {}); a bound at or below 0 admits unphysical parameters", sig(f.low, 4), sig(f.high, 4));
        }
        b[i] = (cl, ch);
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
        "free_directions": free_directions(inv, bounds),
        "search": {"starts_evaluated": inv.starts_evaluated, "starts_polished": inv.starts_polished, "seconds": seconds},
    })
}

/// Number of independent directions of the coded Jacobian rows (rank by
/// Gram–Schmidt with a 1e-9 relative cut-off).
fn jacobian_rank(j: &[Vec<f64>]) -> usize {
    let mut basis: Vec<Vec<f64>> = Vec::new();
    for row in j {
        let norm0 = row.iter().map(|x| x * x).sum::<f64>().sqrt();
        let mut r = row.clone();
        for q in &basis {
            let d: f64 = r.iter().zip(q).map(|(a, b)| a * b).sum();
            r.iter_mut().zip(q).for_each(|(a, b)| *a -= d * b);
        }
        let n = r.iter().map(|x| x * x).sum::<f64>().sqrt();
        if norm0 > 0.0 && n > 1e-9 * norm0 {
            basis.push(r.iter().map(|x| x / n).collect());
        }
    }
    basis.len()
}

/// Directions in which the optimum can move without changing any
/// prediction to first order: factors strictly inside their bounds, minus
/// the rank of the Jacobian restricted to them.
fn free_directions(inv: &Inversion, bounds: &[(f64, f64)]) -> usize {
    let interior: Vec<usize> = (0..inv.coded.len()).filter(|&i| inv.coded[i] > bounds[i].0 + 1e-9 && inv.coded[i] < bounds[i].1 - 1e-9).collect();
    let j: Vec<Vec<f64>> = inv.jacobian.iter().map(|row| interior.iter().map(|&i| row[i]).collect()).collect();
    interior.len() - jacobian_rank(&j)
}

fn text(material: &str, model: &Model, chosen: &[Target], bounds: &[(f64, f64)], inv: &Inversion) -> String {
    let mut s = format!("optimum for \"{material}\" (objective {}):\n", sig(inv.objective, 4));
    for ((f, &x), unit) in model.factors.iter().zip(&inv.coded).zip(&model.units) {
        let flag = if x.abs() > 1.0 + 1e-9 { "  OUTSIDE fitted range" } else { "" };
        let u = unit.as_deref().map_or(String::new(), |u| format!(" {u}"));
        s += &format!("  {:<14} {:>14}  (coded {:+.4}){flag}\n", f.name, format!("{}{u}", sig(f.physical(x), 5)), x);
    }
    let free = free_directions(inv, bounds);
    if free > 0 {
        s += &format!(
            "  note: {} response(s) constrain {} factor(s); {free} direction(s) inside the bounds are left free at the optimum, so this is one of many equally good parameter sets\n",
            chosen.len(),
            model.factors.len()
        );
    }
    s += &format!("\n  {:<28} {:>10} {:>10} {:>9}  {:>22}\n", "response [unit]", "target", "predicted", "rel.dev", "reachable in bounds");
    for (i, t) in chosen.iter().enumerate() {
        let (lo, hi) = inv.reachable[i];
        let reach = if inv.out_of_reach.contains(&t.response) { "  OUT OF REACH" } else { "" };
        let unit = ResponseKey::parse(&t.response).map_or("", |k| k.unit());
        s += &format!(
            "  {:<28} {:>10} {:>10} {:>8.2}%  [{:>9}, {:>9}]{reach}\n",
            format!("{} [{unit}]", t.response),
            sig(t.value, 4),
            sig(inv.predicted[i], 4),
            100.0 * inv.relative_deviation[i],
            sig(lo, 4),
            sig(hi, 4)
        );
    }
    s += "\n  local sensitivity dŷ/dx (coded units):\n";
    s += &format!("  {:<28}", "");
    for n in model.names() {
        s += &format!(" {:>10}", n);
    }
    s += "\n";
    for (t, row) in chosen.iter().zip(&inv.jacobian) {
        s += &format!("  {:<28}", t.response);
        for g in row {
            s += &format!(" {:>10}", sig(*g, 3));
        }
        s += "\n";
    }
    s
}
