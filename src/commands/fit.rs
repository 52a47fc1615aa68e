//! `ft4cal fit`: response equations from a sweep directory.

use crate::cli::{FitArgs, Format};
use anyhow::Context;
use ft4cal::doe::fit::{fit_response, FitOptions, ResponseFit};
use ft4cal::doe::model::{parse_term, ModelFactor, ModelFile, Quality, ResponseEntry};
use ft4cal::doe::results::read_sweep_dir;
use ft4cal::report::figures;
use ft4cal::util::{sig, write_atomic};
use serde_json::{json, Map, Value};
use std::path::{Path, PathBuf};

pub fn run(a: &FitArgs) -> anyhow::Result<()> {
    if !(a.alpha > 0.0 && a.alpha < 1.0) {
        anyhow::bail!("--alpha {}: must lie strictly between 0 and 1", a.alpha);
    }
    let res = read_sweep_dir(&a.results)?;
    let names: Vec<String> = res.factors.iter().map(|f| f.name.clone()).collect();
    let terms = match &a.terms {
        Some(t) => Some(
            t.iter()
                .filter(|s| s.trim() != "1")
                .map(|s| parse_term(s.trim(), &names).map_err(|m| anyhow::anyhow!("--terms: {m}")))
                .collect::<anyhow::Result<Vec<_>>>()?,
        ),
        None => None,
    };
    let opts = FitOptions { terms, selection: a.select, alpha: a.alpha };
    for (run, why) in &res.excluded {
        eprintln!("excluded run {run}: {why}");
    }
    let mut fits: Vec<ResponseFit> = Vec::new();
    for (key, obs) in &res.responses {
        let f = fit_response(key.as_str(), &res.factors, obs, &opts).with_context(|| format!("fitting {key}"))?;
        fits.push(f);
    }
    if fits.is_empty() {
        anyhow::bail!("{}: no response has any usable run", a.results.display());
    }
    let model = ModelFile {
        factors: res.factors.iter().map(|f| ModelFactor { name: f.name.clone(), low: f.low, high: f.high, unit: ft4cal::config::scene::parameter_unit(&f.name).map(str::to_string) }).collect(),
        responses: fits.iter().map(|f| entry(f, &res)).collect(),
    };
    write_atomic(&a.out, serde_json::to_string_pretty(&model)?.as_bytes()).with_context(|| format!("writing {}", a.out.display()))?;
    let mut figs = Vec::new();
    for f in &fits {
        let unit = ft4cal::responses::ResponseKey::parse(&f.name).map_or("", |k| k.unit());
        let me = figure_path(&a.out, &f.name, "main-effects");
        figures::main_effects(&me, f, unit)?;
        figs.push(me);
        if !f.effects.is_empty() {
            let hn = figure_path(&a.out, &f.name, "half-normal");
            figures::half_normal(&hn, f)?;
            figs.push(hn);
        }
    }
    match a.format {
        Format::Json => println!("{}", serde_json::to_string_pretty(&json!({"model": a.out, "fits": fits, "figures": figs, "excluded": res.excluded}))?),
        _ => {
            for f in &fits {
                print!("{}", summary(f));
            }
            println!("model written to {}", a.out.display());
            for p in figs {
                println!("figure: {}", p.display());
            }
        }
    }
    Ok(())
}

fn figure_path(model: &Path, response: &str, kind: &str) -> PathBuf {
    let stem = model.file_stem().map_or("model".into(), |s| s.to_string_lossy().into_owned());
    model.with_file_name(format!("{stem}.{response}.{kind}.svg"))
}

fn entry(f: &ResponseFit, res: &ft4cal::doe::results::SweepResults) -> ResponseEntry {
    let mut terms = Map::new();
    terms.insert("1".into(), Value::from(f.intercept));
    for (name, (_, c)) in f.term_names.iter().zip(&f.terms) {
        terms.insert(name.clone(), Value::from(*c));
    }
    let missing: Vec<usize> = res.missing.iter().filter(|(k, _)| k.as_str() == f.name).map(|(_, r)| *r).collect();
    let mut details = serde_json::to_value(f).unwrap_or(Value::Null);
    if let Value::Object(m) = &mut details {
        for k in ["name", "intercept", "term_names", "r2", "adj_r2", "relative_prediction_error"] {
            m.remove(k);
        }
        m.insert("excluded_runs".into(), json!(res.excluded.iter().map(|(r, _)| r).collect::<Vec<_>>()));
        m.insert("runs_without_this_response".into(), json!(missing));
    }
    ResponseEntry {
        name: f.name.clone(),
        unit: ft4cal::responses::ResponseKey::parse(&f.name).map(|k| k.unit().to_string()),
        terms,
        quality: Some(Quality { r2: Some(f.r2), adj_r2: f.adj_r2, relative_prediction_error: f.relative_prediction_error }),
        fit: Some(details),
    }
}

fn summary(f: &ResponseFit) -> String {
    let mut s = format!("\n{} = {}", f.name, sig(f.intercept, 4));
    for (n, (_, c)) in f.term_names.iter().zip(&f.terms) {
        s += &format!(" {} {}·{n}", if *c < 0.0 { "-" } else { "+" }, sig(c.abs(), 4));
    }
    s += &format!("\n  terms: {}\n", f.selection);
    for g in &f.aliases {
        s += &format!("  aliased: {} = {}\n", g.term, g.aliases.join(" = "));
    }
    for t in &f.inestimable {
        s += &format!("  dropped: {t}\n");
    }
    let opt = |v: Option<f64>| v.map_or("n/a".to_string(), |x| sig(x, 4));
    s += &format!(
        "  runs {}, R² {}, adj. R² {}, relative prediction error {}\n",
        f.runs_used.len(),
        sig(if f.r2.abs() < 1e-12 { 0.0 } else { f.r2 }, 4),
        opt(f.adj_r2),
        opt(f.relative_prediction_error)
    );
    if let Some(c) = &f.curvature {
        s += &format!(
            "  curvature: centre {} vs factorial {} (difference {}{})\n",
            sig(c.center_mean, 4),
            sig(c.factorial_mean, 4),
            sig(c.difference, 3),
            match c.significant {
                Some(true) => ", significant: the linear+interaction model misses curvature",
                Some(false) => ", not significant",
                None => ", no residual d.o.f. to test it",
            }
        );
    }
    s
}
