//! `report.html` of the main job: built by `ft4cal report` from a
//! calibration directory assembled from the committed main job
//! (`validation/main-job/`: design, results, inversion with intervals,
//! the validation run), one run marked failed as a sweep marks it, refit
//! by `ft4cal fit` and exported by `ft4cal export`; then rendered by
//! headless Chromium (Debian's `chromium-headless-shell`, installed by
//! scripts/test.sh).

use crate::helpers::{ft4cal, repo, require_program};
use std::path::Path;

const CHROMIUM: &str = "chromium-headless-shell";

fn copy(from: &str, to: &Path) {
    std::fs::create_dir_all(to.parent().unwrap()).unwrap();
    std::fs::copy(repo(from), to).unwrap_or_else(|e| panic!("{from}: {e}"));
}

/// Run headless Chromium on `page` with `args`; stdout on success.
fn chromium(page: &Path, args: &[&str]) -> String {
    let o = std::process::Command::new(CHROMIUM)
        .args(["--no-sandbox", "--disable-gpu", "--allow-file-access-from-files"])
        .args(args)
        .arg(format!("file://{}", page.display()))
        .output()
        .unwrap_or_else(|e| panic!("{CHROMIUM}: {e} (scripts/test.sh installs it)"));
    assert!(o.status.success(), "{CHROMIUM} failed: {}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Mark run 3 of `results.csv` failed, as the sweep of 2026-12-21 wrote
/// it when that run's compression found no steady window (before loading
/// holds had their allowance; the message in that sweep's wording): no
/// compressibility, status `failed`, the stage's message. Every run of the
/// committed main job succeeded, and the report must still show a failure
/// and its cause.
fn fail_run_3(results: &Path) {
    let message = "compress: extraction no steady window in stage `compress:1000Pa` column `head_z_m`: over the last 4.0552e-3 s (60 samples) the trend changes by 0.018 of the reference (window mean or given scale; accepted ≤ 0.002); run the stage longer or relax the criterion";
    let mut reader = csv::Reader::from_path(results).unwrap();
    let head = reader.headers().unwrap().clone();
    let col = |name: &str| head.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name}"));
    let (run, comp, status, msg) = (col("run"), col("compressibility"), col("status"), col("message"));
    let mut rows: Vec<Vec<String>> = reader.records().map(|r| r.unwrap().iter().map(str::to_owned).collect()).collect();
    let row = rows.iter_mut().find(|r| r[run] == "3").expect("run 3");
    assert_eq!(row[status], "ok", "run 3 of the committed main job succeeded");
    (row[comp], row[status], row[msg]) = (String::new(), "failed".into(), message.into());
    let mut writer = csv::Writer::from_path(results).unwrap();
    writer.write_record(&head).unwrap();
    for r in &rows {
        writer.write_record(r).unwrap();
    }
    writer.flush().unwrap();
}

#[test]
fn report_html_of_the_main_job_renders_in_chromium() {
    require_program(CHROMIUM);
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("cal");
    let q = "validation/main-job";
    copy(&format!("{q}/design.json"), &dir.join("sweep/design.json"));
    copy(&format!("{q}/results.csv"), &dir.join("sweep/results.csv"));
    fail_run_3(&dir.join("sweep/results.csv"));
    copy(&format!("{q}/inversion.json"), &dir.join("inversion.json"));
    copy(&format!("{q}/uncertainty.svg"), &dir.join("uncertainty.svg"));
    copy(&format!("{q}/validation-responses.json"), &dir.join("validation/responses.json"));
    ft4cal().args(["fit", "--results"]).arg(dir.join("sweep")).arg("--out").arg(dir.join("model.json")).assert().success();
    ft4cal().args(["export", "--study"]).arg(repo("examples/studies/quick.toml")).arg("--invert").arg(dir.join("inversion.json")).arg("--out").arg(dir.join("material.liggghts")).assert().success();
    ft4cal().args(["report", "--dir"]).arg(&dir).assert().success();

    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    for section in ["parameters", "study", "fits", "inversion", "validation", "material", "provenance"] {
        assert!(html.contains(&format!("id=\"{section}\"")), "section {section}");
    }
    assert!(html.contains("Calibration for Lactohale 100") && !html.contains("is missing"), "every part found");
    assert_eq!(html.matches("<tr class=\"failed\">").count(), 1 + 1, "run 3 failed; 1 target out of reach");
    assert!(html.contains("run 3 (failed): compress") && html.contains("no steady window"), "failures with their causes");
    assert!(html.contains("target: τ = 0.608·σ + 0.140 kPa"), "the validation locus against the target's");
    assert!(html.contains("cohesionEnergyDensity peratomtypepair 2 3.093700127169116e4"), "the exported material");
    assert_eq!(html.matches("Lack of fit: no test").count(), 6, "lack of fit per response (no repeats in the main job)");
    let svgs = html.matches("<svg").count();
    // 6 responses × (main effects + half-normal), the draws, the target
    // locus; the validation run's own figures are not committed.
    assert_eq!(svgs, 6 * 2 + 1 + 1, "inline figures");
    assert!(!html.contains("https://") && html.matches("http://").count() == html.matches("xmlns=\"http://www.w3.org/2000/svg\"").count(), "no network reference but the SVG namespace");
    assert!(!html.contains(" src=") && html.matches(" href=\"").count() == html.matches(" href=\"#").count(), "no external resource or link");

    // Chromium parses the page into the same figures and sections, and draws it.
    let dom = chromium(&dir.join("report.html"), &["--headless", "--dump-dom"]);
    assert_eq!(dom.matches("<svg").count(), svgs, "every inline SVG survived parsing");
    assert!(dom.contains("id=\"provenance\"") && dom.contains("</html>"), "the whole document");
    let shot = tmp.path().join("report.png");
    chromium(&dir.join("report.html"), &["--headless", &format!("--screenshot={}", shot.display()), "--window-size=1200,4000"]);
    let png = std::fs::read(&shot).unwrap();
    assert!(png.starts_with(b"\x89PNG") && png.len() > 50_000, "a drawn page ({} bytes)", png.len());
}

#[test]
fn report_needs_an_inversion_and_says_what_else_is_missing() {
    let tmp = tempfile::tempdir().unwrap();
    let o = ft4cal().args(["report", "--dir"]).arg(tmp.path()).output().unwrap();
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("inversion.json: missing"), "{}", String::from_utf8_lossy(&o.stderr));
    // The material's name is text from the user's targets file: escaped.
    let mut inv = crate::helpers::read_json(&repo("validation/quick-replicated/inversion.json"));
    inv["material"] = "Lactose <b>x</b> & co".into();
    std::fs::write(tmp.path().join("inversion.json"), inv.to_string()).unwrap();
    ft4cal().args(["report", "--dir"]).arg(tmp.path()).assert().success();
    let html = std::fs::read_to_string(tmp.path().join("report.html")).unwrap();
    assert!(html.contains("Lactose &lt;b&gt;x&lt;&#x2F;b&gt; &amp; co") && !html.contains("<b>x</b>"), "escaped material name");
    for missing in ["sweep/results.csv is missing", "model.json is missing", "validation/responses.json is missing", "material.liggghts is missing"] {
        assert!(html.contains(missing), "{missing}");
    }
}
