//! `ft4cal design`: print a two-level design with its aliasing.

use crate::cli::{DesignArgs, TableFormat};
use ft4cal::config::Study;
use ft4cal::doe::design_file::{warnings, DesignDoc};
use ft4cal::doe::design::roman;
use ft4cal::doe::Design;
use ft4cal::util::sig;

/// Build the design the arguments describe (study file, or flags).
pub fn design_from_args(a: &DesignArgs) -> anyhow::Result<Design> {
    if let Some(path) = &a.study {
        return Ok(Study::load(path)?.design);
    }
    if a.factors.is_empty() {
        anyhow::bail!("no factors: give --factor NAME=LOW:HIGH (repeat per factor) or --study FILE");
    }
    let d = Design::from_spec(a.factors.clone(), a.runs, &a.generators, a.center.unwrap_or(0))?;
    let mut d = d.replicated(a.replicates.unwrap_or(1), a.seed.unwrap_or(ft4cal::doe::design::DEFAULT_SEED))?;
    if let Some(s) = &a.seeds {
        d.seeds = ft4cal::doe::design::SeedScheme::parse(s).map_err(anyhow::Error::msg)?;
    }
    let d = match &a.foldover {
        Some(on) => d.folded_over(on)?,
        None => d,
    };
    Ok(match a.axial {
        Some(alpha) => d.with_axial(alpha)?,
        None => d,
    })
}

pub fn run(a: &DesignArgs) -> anyhow::Result<()> {
    let d = design_from_args(a)?;
    for w in warnings(&d) {
        eprintln!("warning: {w}");
    }
    match a.format {
        TableFormat::Json => println!("{}", serde_json::to_string_pretty(&DesignDoc::new(&d))?),
        TableFormat::Csv => print!("{}", csv_table(&d)?),
        TableFormat::Text => print!("{}", text(&d)),
    }
    Ok(())
}

fn csv_table(d: &Design) -> anyhow::Result<String> {
    let names = d.names();
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["run".to_string(), "center".to_string(), "replicate".to_string(), "seed".to_string(), "folded".to_string(), "axial".to_string()];
    header.extend(names.iter().cloned());
    header.extend(names.iter().map(|n| format!("{n}_coded")));
    w.write_record(&header)?;
    for r in d.runs() {
        let mut row = vec![r.run.to_string(), r.center.to_string(), r.replicate.to_string(), r.seed.to_string(), r.folded.to_string(), r.axial.to_string()];
        row.extend(d.physical(&r).iter().map(|v| v.to_string()));
        row.extend(r.coded.iter().map(|&x| coded(x)));
        w.write_record(&row)?;
    }
    Ok(String::from_utf8(w.into_inner()?)?)
}

/// A coded level: `-1`, `0`, `1`, or α to 4 digits.
fn coded(x: f64) -> String {
    if x.fract() == 0.0 { format!("{}", x as i64) } else { sig(x, 4) }
}

fn text(d: &Design) -> String {
    let names = d.names();
    let k = names.len();
    let p = d.generators.len();
    let mut s = String::new();
    let kind = if p == 0 { format!("full factorial 2^{k}") } else { format!("fractional factorial 2^({k}-{p})") };
    if d.replicates > 1 {
        s += &format!("{kind}: {} runs × {} replicates + {} centre point(s), seeds from {}\n", d.factorial_runs(), d.replicates, d.center_points, d.seed);
    } else {
        s += &format!("{kind}: {} runs + {} centre point(s)\n", d.factorial_runs(), d.center_points);
    }
    for (i, f) in d.factors.iter().enumerate() {
        let role = if d.base_factors().contains(&i) { "base" } else { "generated" };
        s += &format!("  {} = {:<12} low {:>10}  high {:>10}  ({role})\n", ft4cal::doe::word::letter(i), f.name, sig(f.low, 6), sig(f.high, 6));
    }
    if let Some(f) = d.foldover {
        s += &format!("fold-over on {}: {} more runs after the centre points\n", f.name(&names), d.factorial_runs() * d.replicates);
    }
    if let Some(alpha) = d.axial {
        s += &format!("axial runs at coded ±{}: {} more runs at the end (fit offers NAME^2 terms)\n", sig(alpha, 4), 2 * k * d.replicates);
    }
    if p > 0 {
        s += &format!("generators{}: {}\n", if d.foldover.is_some() { " (of the first half)" } else { "" }, d.generator_names().join(", "));
    }
    if !d.defining_relation().is_empty() {
        let dr: Vec<String> = d.defining_relation().iter().map(|w| format!("{} ({})", w.name(&names), w.letters())).collect();
        s += &format!("defining relation: I = {}\n", dr.join(" = "));
        s += &format!("resolution: {}\n", roman(d.resolution().unwrap_or(0)));
        s += "aliases (words up to length 3 shown):\n";
        for e in d.low_order_effects() {
            let a: Vec<String> = d.aliases(e).iter().filter(|w| w.len() <= 3).map(|w| w.name(&names)).collect();
            if !a.is_empty() {
                s += &format!("  {} = {}\n", e.name(&names), a.join(" = "));
            }
        }
    } else {
        s += "resolution: full (no effects aliased)\n";
    }
    s += &format!("\n{:>4} {:>6} {:>4} {:>6}", "run", "centre", "rep", "seed");
    for n in &names {
        s += &format!(" {:>12}", n);
    }
    s += "\n";
    for r in d.runs() {
        s += &format!("{:>4} {:>6} {:>4} {:>6}", r.run, if r.center { "yes" } else if r.folded { "fold" } else if r.axial { "axial" } else { "" }, r.replicate, r.seed);
        for (v, x) in d.physical(&r).iter().zip(&r.coded) {
            let sign = if *x > 0.0 { "+" } else { "" };
            s += &format!(" {:>12}", format!("{} ({sign}{})", sig(*v, 4), coded(*x)));
        }
        s += "\n";
    }
    s
}
