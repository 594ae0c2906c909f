//! The suite report: one self-contained HTML page (no scripts, no network,
//! inline SVG) of a [`SuiteReport`], the experiment on many scenes: a bar
//! chart of the success rate without and with projection per scene and
//! pooled, with 95% interval whiskers, the table of every scene and the
//! pooled row, and the failure classes that reality raised and projection
//! did not foresee. Its charts, tables and style are those of the
//! experiment report ([`crate::report`]).

use std::fmt::Write as _;

use prospect_suite::{SceneRow, SuiteReport};

use crate::report::{Axis, Bar, bar_chart, ci, escape, page_start};

/// The colours of the two ways of running, as in the experiment report.
const WITHOUT: &str = "#9e9e9e";
const WITH: &str = "#1f77b4";

/// The page of `report`, headed by `title`.
///
/// ```
/// use std::path::Path;
/// use std::sync::Arc;
/// use prospect_fetch_deliver::experiment::ExperimentConfig;
/// use prospect_fetch_deliver::{Domain, ProjectionSettings, Scene};
/// use prospect_suite::{SuiteScene, run_suite};
/// let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes/breakfast.toml");
/// let scene = SuiteScene { domain: Domain::new(Scene::load(&file)?)?, feasibility: None };
/// let config = ExperimentConfig {
///     runs: 1,
///     seed: 1,
///     projection: ProjectionSettings { rollouts: 1, max_rollouts: 1, ..ProjectionSettings::default() },
///     reprojection: None,
/// };
/// let report = run_suite(&[scene], &config, &|| {}, &|| false)?;
/// let html = prospect_record::suite_report::render_suite("a suite", &report);
/// assert!(html.starts_with("<!DOCTYPE html>") && html.contains("<td>pooled</td>"));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn render_suite(title: &str, report: &SuiteReport) -> String {
    let mut s = page_start(title);
    let _ = write!(
        s,
        "<p>{} scenes, {} scenario runs without projection and {} with per scene, seed {} (the same for every scene). The pooled row takes every transport of every scene together. Intervals are 95% confidence intervals: Wilson score intervals for rates, and for failures per run seeded bootstrap percentile intervals (1999 resamples), which stay within the range of the data.</p>",
        report.scenes.len(),
        report.runs,
        report.runs,
        report.seed
    );
    s.push_str("<h2>Success rate per scene</h2><div class=charts>");
    let rows: Vec<&SceneRow> = report
        .scenes
        .iter()
        .chain(std::iter::once(&report.pooled))
        .collect();
    let bars: Vec<Bar<'_>> = rows
        .iter()
        .flat_map(|r| {
            [
                Bar {
                    group: &r.name,
                    label: "without",
                    estimate: r.without_projection.success_rate,
                    color: WITHOUT,
                },
                Bar {
                    group: &r.name,
                    label: "with",
                    estimate: r.with_projection.success_rate,
                    color: WITH,
                },
            ]
        })
        .collect();
    s.push_str(&bar_chart(
        "Success rate without and with projection",
        "% of transports delivered",
        100.0,
        Axis::Percent,
        &bars,
    ));
    s.push_str("</div><h2>Scenes</h2>");
    s.push_str(&scene_table(&rows));
    s.push_str(
        "<p>found: of the feasible transports (all projected transports when the feasibility oracle was not asked), those whose projection found at least one successful rollout; fidelity: of the projected transports, those where reality's first try with the projected parameters succeeded; held: transports that began while the robot still held an earlier transport's object and failed, both ways together.</p>",
    );
    s.push_str(&unforeseen_table(&report.pooled));
    s.push_str("</body></html>\n");
    s
}

/// The table of every scene and, last, the pooled row.
fn scene_table(rows: &[&SceneRow]) -> String {
    let mut s = String::from(
        "<table><caption>Per scene, and pooled</caption><tr><th>scene</th><th>file</th><th>transports</th><th>feasible</th><th>delivered without [%]</th><th>delivered with [%]</th><th>failures / run without</th><th>failures / run with</th><th>found [%]</th><th>fidelity [%]</th><th>projection p50 [ms]</th><th>p99 [ms]</th><th>held</th></tr>",
    );
    let ms = |x: Option<f64>| x.map_or("-".to_owned(), |v| format!("{v:.1}"));
    for r in rows {
        let _ = write!(
            s,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(&r.name),
            escape(&r.file.display().to_string()),
            r.transports,
            r.feasible_transports
                .map_or("-".to_owned(), |n| n.to_string()),
            ci(&r.without_projection.success_rate, 100.0, 1),
            ci(&r.with_projection.success_rate, 100.0, 1),
            ci(&r.without_projection.failures_per_run, 1.0, 2),
            ci(&r.with_projection.failures_per_run, 1.0, 2),
            ci(&r.projection_found_rate, 100.0, 1),
            ci(&r.fidelity.first_try_success_rate, 100.0, 1),
            ms(r.projection_wall_ms_p50),
            ms(r.projection_wall_ms_p99),
            r.failed_while_holding,
        );
    }
    s.push_str("</table>");
    s
}

/// The failure classes of reality's failed first tries, pooled: those the
/// chosen rollout had not raised, by class, and those it had.
fn unforeseen_table(pooled: &SceneRow) -> String {
    let f = &pooled.fidelity;
    let mut s = format!(
        "<table><caption>Failed first tries, pooled ({} of {} projected transports)</caption><tr><th>reality's failure</th><th>transports</th></tr>",
        f.foreseen + f.unforeseen.values().sum::<usize>(),
        f.transports
    );
    for (class, n) in &f.unforeseen {
        let _ = write!(
            s,
            "<tr><td>{} (not foreseen)</td><td>{n}</td></tr>",
            escape(class)
        );
    }
    let _ = write!(
        s,
        "<tr><td>foreseen by the chosen rollout</td><td>{}</td></tr></table>",
        f.foreseen
    );
    s
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)] // a test that cannot load its assets fails

    use std::path::Path;

    use prospect_fetch_deliver::experiment::ExperimentConfig;
    use prospect_fetch_deliver::{Domain, ProjectionSettings, Scene};
    use prospect_suite::{SuiteScene, run_suite};

    use super::*;

    fn suite() -> SuiteReport {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let scenes: Vec<SuiteScene> = [
            "assets/scenes/breakfast.toml",
            "tests/scenes/undeliverable_first.toml",
        ]
        .iter()
        .map(|f| SuiteScene {
            domain: Domain::new(Scene::load(&root.join(f)).unwrap()).unwrap(),
            feasibility: None,
        })
        .collect();
        let config = ExperimentConfig {
            runs: 2,
            seed: 3,
            projection: ProjectionSettings {
                rollouts: 2,
                max_rollouts: 4,
                ..ProjectionSettings::default()
            },
            reprojection: None,
        };
        run_suite(&scenes, &config, &|| {}, &|| false).unwrap()
    }

    /// The cells of every table row whose first cell is `name`.
    fn row_cells<'a>(html: &'a str, name: &str) -> Vec<&'a str> {
        let open = format!("<tr><td>{}</td>", escape(name));
        let at = html.find(&open).unwrap_or_else(|| panic!("no row {name}"));
        let end = at + html[at..].find("</tr>").unwrap();
        html[at + "<tr><td>".len()..end]
            .split("</td><td>")
            .map(|c| c.trim_end_matches("</td>"))
            .collect()
    }

    /// `value [low, high]` of a cell printed by `ci`.
    fn interval(cell: &str) -> (f64, f64, f64) {
        let (value, rest) = cell.split_once(" <span class=ci>[").expect(cell);
        let (lo, hi) = rest
            .trim_end_matches("]</span>")
            .split_once(", ")
            .expect(cell);
        (
            value.parse().unwrap(),
            lo.parse().unwrap(),
            hi.parse().unwrap(),
        )
    }

    #[test]
    fn the_page_has_every_scene_and_the_pooled_row_with_rates_in_range() {
        let report = suite();
        let html = render_suite("suite <test>", &report);
        assert!(html.contains("<h1>suite &lt;test&gt;</h1>"));
        for row in report.scenes.iter().chain(std::iter::once(&report.pooled)) {
            let cells = row_cells(&html, &row.name);
            assert_eq!(cells.len(), 13, "{cells:?}");
            assert_eq!(cells[2], row.transports.to_string());
            // Rates in percent, between 0 and 100, no interval below 0 or
            // reversed; the printed value is the report's.
            for (i, e) in [
                (4, row.without_projection.success_rate),
                (5, row.with_projection.success_rate),
                (8, row.projection_found_rate),
                (9, row.fidelity.first_try_success_rate),
            ] {
                let (v, lo, hi) = interval(cells[i]);
                assert!((0.0..=100.0).contains(&v), "{}", cells[i]);
                assert!(
                    0.0 <= lo && lo <= v && v <= hi && hi <= 100.0,
                    "{}",
                    cells[i]
                );
                assert!((v - 100.0 * e.value).abs() < 0.051, "{} vs {e:?}", cells[i]);
            }
            for i in [6, 7] {
                let (v, lo, hi) = interval(cells[i]);
                assert!(0.0 <= lo && lo <= v && v <= hi, "{}", cells[i]);
            }
        }
        // The pooled row holds every transport of every scene.
        let pooled: usize = report.scenes.iter().map(|r| r.transports).sum();
        assert_eq!(row_cells(&html, "pooled")[2], pooled.to_string());

        // One chart: two bars per scene and two pooled, on a 0-100 axis,
        // each scene named once below its bars, whiskers inside the axis.
        let bars = html.matches("<rect class=bar").count();
        assert_eq!(bars, 2 * (report.scenes.len() + 1));
        for row in &report.scenes {
            assert_eq!(
                html.matches(&format!("<title>{}</title>", escape(&row.name)))
                    .count(),
                1,
                "{}",
                row.name
            );
        }
        for tag in html.split("<line class=whisker").skip(1) {
            let tag = &tag[..tag.find("/>").unwrap()];
            for key in [" y1=\"", " y2=\""] {
                let from = tag.find(key).unwrap() + key.len();
                let y: f64 = tag[from..from + tag[from..].find('"').unwrap()]
                    .parse()
                    .unwrap();
                assert!((30.0 - 1e-9..=250.0 + 1e-9).contains(&y), "{tag}");
            }
        }
        assert!(html.contains(">100</text>") && html.contains("Failed first tries, pooled"));
    }
}
