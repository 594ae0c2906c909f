//! The experiment report: one self-contained HTML page (no scripts, no
//! network, inline SVG) with the experiment's tables, Figure-7-style bar
//! charts with 95% confidence intervals, a top-down map of the scene with
//! the base poses that were sampled, chosen and failed (coloured by failure
//! class), and the task tree of one run as a collapsible tree.

use std::fmt::Write as _;

use prospect_designators::Kind;
use prospect_fetch_deliver::experiment::{ExperimentReport, Summary};
use prospect_fetch_deliver::pose::base_of;
use prospect_fetch_deliver::scenario::ScenarioRun;
use prospect_introspect::Estimate;
use prospect_plan_core::{FailureClass, Status, TaskNode, TaskTree};
use prospect_world::World;

/// Where a base pose came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PoseSource {
    /// Sampled in a projection rollout.
    Rollout,
    /// Driven to in the real execution.
    Reality,
    /// Chosen by projection (a pick or place base of the chosen rollout).
    Chosen,
}

/// One base pose on the map.
#[derive(Debug, Clone, PartialEq)]
pub struct MapPose {
    /// World x, y (metres) and yaw (radians).
    pub x: f64,
    /// World y.
    pub y: f64,
    /// Heading.
    pub yaw: f64,
    /// Where it came from.
    pub source: PoseSource,
    /// `reached` or the failure class that made the robot leave it.
    pub outcome: String,
}

/// The outcome classes the map and legend colour, in legend order.
pub const OUTCOME_COLORS: [(&str, &str); 7] = [
    ("reached", "#2e9d4a"),
    ("navigation-goal-in-collision", "#d62728"),
    ("navigation-pose-unreachable", "#9467bd"),
    ("manipulation-goal-in-collision", "#ff7f0e"),
    ("manipulation-pose-unreachable", "#1f77b4"),
    ("object-unreachable", "#17becf"),
    ("other failure", "#7f7f7f"),
];

fn outcome_color(outcome: &str) -> &'static str {
    OUTCOME_COLORS
        .iter()
        .find(|(o, _)| *o == outcome)
        .map_or("#7f7f7f", |(_, c)| c)
}

/// The legend's class of `class`: the first of [`OUTCOME_COLORS`] it is
/// (a domain's class takes the colour of the paper's class it is below),
/// else `other failure`.
fn legend_class(class: FailureClass) -> String {
    OUTCOME_COLORS
        .iter()
        .find(|(o, _)| class.is_a_named(o))
        .map_or("other failure", |(o, _)| o)
        .to_owned()
}

/// The base poses a task tree drove to (`going` motions), each with
/// `reached` or the failure class that ended it: the motion's own failure,
/// or the failure of the action that followed the navigation there
/// (picking up or placing from that base).
pub fn base_poses(tree: &TaskTree, source: PoseSource) -> Vec<MapPose> {
    let mut out = Vec::new();
    for n in tree.nodes() {
        if n.name != "going" || n.kind != Some(Kind::Motion) {
            continue;
        }
        let Some(p) = n.designator().and_then(|d| d.get_pose("pose")) else {
            continue;
        };
        let b = base_of(p);
        let outcome = match n.status {
            Status::Failed => n
                .failure
                .as_ref()
                .map_or("other failure".to_owned(), |f| legend_class(f.class)),
            _ => after_navigation(tree, n),
        };
        out.push(MapPose {
            x: b.x,
            y: b.y,
            yaw: b.yaw,
            source,
            outcome,
        });
    }
    out
}

fn after_navigation(tree: &TaskTree, going: &TaskNode) -> String {
    let navigating = going
        .parent
        .and_then(|p| tree.get(p))
        .filter(|p| p.name == "navigating");
    let next = navigating.and_then(|n| tree.next_siblings(n.id).find(|s| s.is_action()));
    match next {
        Some(s) if s.status == Status::Failed => s
            .failure
            .as_ref()
            .map_or("other failure".to_owned(), |f| legend_class(f.class)),
        _ => "reached".to_owned(),
    }
}

/// Every base pose of a scenario run: its reality, its rollouts and the
/// projections' choices.
pub fn run_poses(run: &ScenarioRun) -> Vec<MapPose> {
    let mut v = Vec::new();
    for p in &run.projections {
        for r in &p.rollouts {
            if let Some(t) = &r.tree {
                v.extend(base_poses(t, PoseSource::Rollout));
            }
        }
    }
    v.extend(base_poses(&run.tree, PoseSource::Reality));
    for p in &run.projections {
        if let Some(c) = p.chosen_parameters() {
            for b in [c.pick_base_pose(), c.place_base_pose()] {
                v.push(MapPose {
                    x: b.x,
                    y: b.y,
                    yaw: b.yaw,
                    source: PoseSource::Chosen,
                    outcome: "reached".to_owned(),
                });
            }
        }
    }
    v
}

/// Escapes text for HTML.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// `value [low, high]` of `e` times `scale`, the interval in a `ci` span.
pub(crate) fn ci(e: &Estimate, scale: f64, digits: usize) -> String {
    format!(
        "{:.d$} <span class=ci>[{:.d$}, {:.d$}]</span>",
        e.value * scale,
        e.ci_low * scale,
        e.ci_high * scale,
        d = digits
    )
}

/// One bar of a chart: label, estimate, colour.
pub(crate) struct Bar<'a> {
    /// The group it is drawn in (named once below consecutive bars of it).
    pub(crate) group: &'a str,
    /// Its own name, below it.
    pub(crate) label: &'a str,
    /// Its height and whisker.
    pub(crate) estimate: Estimate,
    /// Its fill.
    pub(crate) color: &'a str,
}

/// The value axis of a bar chart.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Axis {
    /// A rate in percent: 0 to 100, whatever the bars.
    Percent,
    /// Counts or durations: 0 to a round number at or above the highest
    /// bar and whisker.
    Fit,
}

/// The top of a fitted axis and its tick step for data up to `max`: a step
/// of 1, 2, 2.5 or 5 times a power of ten giving at most four intervals,
/// and the first multiple of it at or above `max`.
fn fit_axis(max: f64) -> (f64, f64) {
    if !max.is_finite() || max <= 0.0 {
        return (1.0, 0.25);
    }
    let raw = max / 4.0;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * magnitude)
        .find(|s| *s >= raw * (1.0 - 1e-9))
        .unwrap_or(10.0 * magnitude);
    let top = (max / step - 1e-9).ceil().max(1.0) * step;
    (top, step)
}

/// A tick label: no decimals for whole numbers, else up to two, trailing
/// zeros dropped.
fn tick_label(v: f64) -> String {
    let s = format!("{v:.2}");
    s.trim_end_matches('0').trim_end_matches('.').to_owned()
}

/// A grouped bar chart with confidence-interval whiskers, as inline SVG:
/// 520 px wide, wider when it has more than a dozen bars.
pub(crate) fn bar_chart(
    title: &str,
    unit: &str,
    scale: f64,
    axis: Axis,
    bars: &[Bar<'_>],
) -> String {
    let (left, bottom, top) = (60.0, 50.0, 30.0);
    let (w, h) = ((left + 10.0 + 36.0 * bars.len() as f64).max(520.0), 300.0);
    let (max, step) = match axis {
        Axis::Percent => (100.0, 25.0),
        Axis::Fit => fit_axis(
            bars.iter()
                .map(|b| (b.estimate.ci_high.max(b.estimate.value)) * scale)
                .fold(0.0f64, f64::max),
        ),
    };
    let plot_h = h - bottom - top;
    let y_of = |v: f64| top + plot_h * (1.0 - (v / max).clamp(0.0, 1.0));
    let mut s = String::new();
    let _ = write!(
        s,
        r#"<figure class=chart><svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" role="img" aria-label="{t}"><text x="{x}" y="18" text-anchor="middle" class=title>{t}</text>"#,
        t = escape(title),
        x = w / 2.0
    );
    let ticks = (max / step).round() as u32;
    for k in 0..=ticks {
        let v = step * f64::from(k);
        let y = y_of(v);
        let _ = write!(
            s,
            r##"<line x1="{left}" x2="{x2}" y1="{y:.1}" y2="{y:.1}" stroke="#ddd"/><text x="{tx}" y="{ty:.1}" text-anchor="end" class=tick>{l}</text>"##,
            x2 = w - 10.0,
            tx = left - 6.0,
            ty = y + 4.0,
            l = tick_label(v)
        );
    }
    let _ = write!(
        s,
        r#"<text x="14" y="{y}" transform="rotate(-90 14 {y})" text-anchor="middle" class=tick>{u}</text>"#,
        y = top + plot_h / 2.0,
        u = escape(unit)
    );
    let n = bars.len().max(1) as f64;
    let slot = (w - left - 10.0) / n;
    let bw = slot * 0.6;
    for (i, b) in bars.iter().enumerate() {
        let x = left + slot * i as f64 + (slot - bw) / 2.0;
        let v = b.estimate.value * scale;
        let y = y_of(v);
        let cx = x + bw / 2.0;
        let (lo, hi) = (
            y_of(b.estimate.ci_low * scale),
            y_of(b.estimate.ci_high * scale),
        );
        let _ = write!(
            s,
            r##"<rect class=bar x="{x:.1}" y="{y:.1}" width="{bw:.1}" height="{bh:.1}" fill="{c}"><title>{g} {l}: {v:.2}</title></rect><line class=whisker x1="{cx:.1}" x2="{cx:.1}" y1="{lo:.1}" y2="{hi:.1}" stroke="#222" stroke-width="1.5"/><line x1="{a:.1}" x2="{b2:.1}" y1="{lo:.1}" y2="{lo:.1}" stroke="#222"/><line x1="{a:.1}" x2="{b2:.1}" y1="{hi:.1}" y2="{hi:.1}" stroke="#222"/><text x="{cx:.1}" y="{vy:.1}" text-anchor="middle" class=value>{v:.1}</text><text x="{cx:.1}" y="{ly:.1}" text-anchor="middle" class=tick>{l}</text>"##,
            bh = (top + plot_h - y).max(0.0),
            c = b.color,
            g = escape(b.group),
            l = escape(b.label),
            a = cx - 6.0,
            b2 = cx + 6.0,
            vy = hi - 4.0,
            ly = h - bottom + 16.0,
        );
    }
    // Each group's name once, centred below its consecutive bars, cut to
    // their width (the whole name in its tooltip).
    let mut i = 0;
    while i < bars.len() {
        let group = bars[i].group;
        let run = bars[i..].iter().take_while(|b| b.group == group).count();
        let cx = left + slot * (i as f64 + run as f64 / 2.0);
        // About 6.5 px per character of an 11 px label.
        let fits = ((slot * run as f64 - 4.0) / 6.5).max(3.0) as usize;
        let shown: String = if group.chars().count() > fits {
            let mut t: String = group.chars().take(fits.saturating_sub(1)).collect();
            t.push('…');
            t
        } else {
            group.to_owned()
        };
        if group.is_empty() {
            i += run;
            continue;
        }
        let _ = write!(
            s,
            r#"<text x="{cx:.1}" y="{gy:.1}" text-anchor="middle" class=tick><title>{g}</title>{t}</text>"#,
            gy = h - bottom + 32.0,
            g = escape(group),
            t = escape(&shown)
        );
        i += run;
    }
    s.push_str("</svg></figure>");
    s
}

/// Font size of the map's labels (px): the `.surface` rule of the style.
const LABEL_FONT_PX: f64 = 9.0;

/// A box on the page (px): the estimated extent of a line of text, or a
/// marker's.
#[derive(Debug, Clone, Copy, PartialEq)]
struct TextBox {
    left: f64,
    top: f64,
    right: f64,
    bottom: f64,
}

impl TextBox {
    /// The box of `text` drawn centred on `x` with its baseline at `y` in a
    /// sans-serif font of `font_px`, estimated from its length: 0.62 em per
    /// character (more than the average advance of a sans-serif's lowercase
    /// letters, digits and underscores), 0.8 em above the baseline, 0.25 em
    /// below it, and 1 px of margin all round.
    fn of_text(text: &str, x: f64, y: f64, font_px: f64) -> Self {
        let half = 0.31 * font_px * text.chars().count() as f64 + 1.0;
        Self {
            left: x - half,
            top: y - 0.8 * font_px - 1.0,
            right: x + half,
            bottom: y + 0.25 * font_px + 1.0,
        }
    }

    fn overlaps(&self, other: &Self) -> bool {
        self.left < other.right
            && other.left < self.right
            && self.top < other.bottom
            && other.top < self.bottom
    }

    /// How far to move the box (right, down) to bring it onto a `w` by `h`
    /// page, where it fits.
    fn onto_page(&self, w: f64, h: f64) -> (f64, f64) {
        let shift = |lo: f64, hi: f64, size: f64| {
            if lo < 0.0 {
                -lo
            } else if hi > size {
                (size - hi).max(-lo)
            } else {
                0.0
            }
        };
        (
            shift(self.left, self.right, w),
            shift(self.top, self.bottom, h),
        )
    }
}

/// Places one-line labels greedily, in the order given: label `(text, x,
/// y)` (centred on `x`, baseline at `y`) takes the first of its candidate
/// positions — where it was asked for, then one, two and three lines above
/// and below, then beside that point to the right and to the left — that,
/// moved onto the `w` by `h` page if it sticks out, overlaps no label placed
/// before it and none of the `obstacles` (markers the labels must not hide).
/// A label with no such position is left out (the map's shapes still name
/// themselves in their tooltips). Returns the placed labels' texts and
/// positions, in the order given.
fn place_labels<'a>(
    labels: &[(&'a str, f64, f64)],
    obstacles: &[TextBox],
    font_px: f64,
    w: f64,
    h: f64,
) -> Vec<(&'a str, f64, f64)> {
    let mut placed: Vec<((&'a str, f64, f64), TextBox)> = Vec::new();
    for &(text, x, y) in labels {
        let asked = TextBox::of_text(text, x, y, font_px);
        let (half, line) = (asked.right - x, asked.bottom - asked.top + 1.0);
        let vertical = [0.0, -1.0, 1.0, -2.0, 2.0, -3.0, 3.0].map(|k| (0.0, k * line));
        let beside = [half + 4.0, -half - 4.0].map(|dx| (dx, 0.0));
        let spot = vertical.iter().chain(beside.iter()).find_map(|&(dx, dy)| {
            let (cx, cy) = (x + dx, y + dy);
            let (sx, sy) = TextBox::of_text(text, cx, cy, font_px).onto_page(w, h);
            let (cx, cy) = (cx + sx, cy + sy);
            let b = TextBox::of_text(text, cx, cy, font_px);
            let free = !placed.iter().any(|(_, p)| p.overlaps(&b))
                && !obstacles.iter().any(|o| o.overlaps(&b));
            free.then_some(((text, cx, cy), b))
        });
        if let Some(p) = spot {
            placed.push(p);
        }
    }
    placed.into_iter().map(|(l, _)| l).collect()
}

/// The top-down map of `world` with `poses`, as inline SVG.
pub fn scene_map(world: &World, poses: &[MapPose]) -> String {
    let env = world.statics().environment();
    let mut rects = Vec::new();
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for s in env.shapes() {
        let (mn, mx) = (s.aabb.mins, s.aabb.maxs);
        // Floors and ceilings would hide everything: only what stands in the way of a base.
        if f64::from(mx.z) < 0.05 || f64::from(mn.z) > 2.0 {
            continue;
        }
        let r = [
            f64::from(mn.x),
            f64::from(mn.y),
            f64::from(mx.x),
            f64::from(mx.y),
        ];
        x0 = x0.min(r[0]);
        y0 = y0.min(r[1]);
        x1 = x1.max(r[2]);
        y1 = y1.max(r[3]);
        rects.push((r, env.link_name(s.link as usize).to_owned()));
    }
    for p in poses {
        x0 = x0.min(p.x - 0.5);
        y0 = y0.min(p.y - 0.5);
        x1 = x1.max(p.x + 0.5);
        y1 = y1.max(p.y + 0.5);
    }
    if x0 > x1 {
        (x0, y0, x1, y1) = (-1.0, -1.0, 1.0, 1.0);
    }
    let scale = 640.0 / (x1 - x0).max(y1 - y0).max(0.1);
    let (w, h) = ((x1 - x0) * scale + 20.0, (y1 - y0) * scale + 20.0);
    // World y points up on the page.
    let px = |x: f64| 10.0 + (x - x0) * scale;
    let py = |y: f64| 10.0 + (y1 - y) * scale;
    let mut s = String::new();
    let _ = write!(
        s,
        r##"<figure class=map><svg xmlns="http://www.w3.org/2000/svg" id="scene-map" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.1} {h:.1}" role="img" aria-label="top-down map of the scene"><rect x="0" y="0" width="{w:.1}" height="{h:.1}" fill="#fbfaf7"/>"##
    );
    for (r, name) in &rects {
        let _ = write!(
            s,
            r##"<rect class=env x="{x:.1}" y="{y:.1}" width="{rw:.1}" height="{rh:.1}" fill="#c9c2b3" stroke="#8a8170" stroke-width="0.5"><title>{n}</title></rect>"##,
            x = px(r[0]),
            y = py(r[3]),
            rw = (r[2] - r[0]) * scale,
            rh = (r[3] - r[1]) * scale,
            n = escape(name)
        );
    }
    let mut objects = Vec::new();
    for o in world.statics().objects() {
        if let Ok(p) = world.object_pose(&o.name) {
            let (x, y) = (px(p.translation.x), py(p.translation.y));
            let _ = write!(
                s,
                r##"<circle class=object cx="{x:.1}" cy="{y:.1}" r="4" fill="#f2c500" stroke="#222" stroke-width="0.5"><title>{n}</title></circle>"##,
                n = escape(&o.name)
            );
            objects.push(TextBox {
                left: x - 5.0,
                top: y - 5.0,
                right: x + 5.0,
                bottom: y + 5.0,
            });
        }
    }
    for p in poses {
        let (x, y) = (px(p.x), py(p.y));
        let c = outcome_color(&p.outcome);
        let (hx, hy) = (x + 9.0 * p.yaw.cos(), y - 9.0 * p.yaw.sin());
        let title = format!(
            "{} ({:.2}, {:.2}, {:.2}): {}",
            match p.source {
                PoseSource::Rollout => "sampled in a rollout",
                PoseSource::Reality => "driven to in execution",
                PoseSource::Chosen => "chosen by projection",
            },
            p.x,
            p.y,
            p.yaw,
            p.outcome
        );
        match p.source {
            PoseSource::Rollout => {
                let _ = write!(
                    s,
                    r#"<g class="pose rollout"><circle cx="{x:.1}" cy="{y:.1}" r="4" fill="{c}" fill-opacity="0.55"/><line x1="{x:.1}" y1="{y:.1}" x2="{hx:.1}" y2="{hy:.1}" stroke="{c}"/><title>{t}</title></g>"#,
                    t = escape(&title)
                );
            }
            PoseSource::Reality => {
                let _ = write!(
                    s,
                    r##"<g class="pose reality"><rect x="{rx:.1}" y="{ry:.1}" width="9" height="9" fill="{c}" stroke="#222"/><line x1="{x:.1}" y1="{y:.1}" x2="{hx:.1}" y2="{hy:.1}" stroke="#222"/><title>{t}</title></g>"##,
                    rx = x - 4.5,
                    ry = y - 4.5,
                    t = escape(&title)
                );
            }
            PoseSource::Chosen => {
                let _ = write!(
                    s,
                    r##"<g class="pose chosen"><circle cx="{x:.1}" cy="{y:.1}" r="8" fill="none" stroke="#000" stroke-width="2"/><title>{t}</title></g>"##,
                    t = escape(&title)
                );
            }
        }
    }
    // Names of the surfaces on top, the larger first (furniture before what
    // lies on it), each where it overlaps no name placed before it and no
    // object.
    let mut wanted: Vec<(f64, &str, f64, f64)> = env
        .surfaces()
        .iter()
        .map(|sfc| {
            (
                sfc.half_extents[0] * sfc.half_extents[1],
                sfc.name.as_str(),
                px(sfc.center[0]),
                // The baseline a third of the font below the centre: the
                // text's middle on the centre.
                py(sfc.center[1]) + LABEL_FONT_PX / 3.0,
            )
        })
        .collect();
    wanted.sort_by(|a, b| b.0.total_cmp(&a.0).then_with(|| a.1.cmp(b.1)));
    let wanted: Vec<(&str, f64, f64)> = wanted.iter().map(|&(_, n, x, y)| (n, x, y)).collect();
    for (name, x, y) in place_labels(&wanted, &objects, LABEL_FONT_PX, w, h) {
        let _ = write!(
            s,
            r##"<text x="{x:.1}" y="{y:.1}" text-anchor="middle" class=surface>{n}</text>"##,
            n = escape(name)
        );
    }
    s.push_str("</svg><figcaption>");
    for (o, c) in OUTCOME_COLORS {
        let _ = write!(
            s,
            r#"<span class=key><span class=swatch style="background:{c}"></span>{o}</span> "#
        );
    }
    s.push_str("<br>dots: base poses sampled in rollouts; squares: driven to in the real execution; rings: chosen by projection. A pose's colour is the failure that made the robot leave it (its own, or the pick-up's or placing's from there).</figcaption></figure>");
    s
}

/// The task tree as nested `<details>`: failed and running tasks open.
pub fn tree_html(tree: &TaskTree) -> String {
    let mut s = String::from("<div class=tree>");
    if let Some(root) = tree.root() {
        node_html(&mut s, tree, root);
    }
    s.push_str("</div>");
    s
}

fn node_html(s: &mut String, tree: &TaskTree, n: &TaskNode) {
    let label = if n.path.as_str().is_empty() {
        n.name.clone()
    } else {
        n.path
            .as_str()
            .rsplit('/')
            .next()
            .unwrap_or(&n.name)
            .to_owned()
    };
    let failure = n
        .raised_failure()
        .map(|f| {
            format!(
                " <span class=failure>{}: {}</span>",
                escape(f.class.name()),
                escape(&f.message)
            )
        })
        .unwrap_or_default();
    let time = n
        .ended
        .map(|t| format!(" <span class=time>{:.1} s</span>", t.sim.as_secs_f64()))
        .unwrap_or_default();
    let head = format!(
        "<span class=name>{}</span> <span class=\"status {st}\">{st}</span>{time}{failure}",
        escape(&label),
        st = n.status
    );
    if n.children.is_empty() {
        let _ = write!(s, "<div class=leaf>{head}</div>");
        return;
    }
    let open = if n.status == Status::Failed || n.parent.is_none() {
        " open"
    } else {
        ""
    };
    let _ = write!(s, "<details{open}><summary>{head}</summary>");
    for c in &n.children {
        if let Some(child) = tree.get(*c) {
            node_html(s, tree, child);
        }
    }
    s.push_str("</details>");
}

fn summary_table(title: &str, w: &Summary) -> String {
    let mut s = format!(
        "<table><caption>{}</caption><tr><th>object</th><th>success rate [%]</th><th>collision failures / run</th><th>reachability failures / run</th><th>failures / run</th><th>runtime / run [s]</th></tr>",
        escape(title)
    );
    let row = |name: &str, x: &Summary| {
        format!(
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(name),
            ci(&x.success_rate, 100.0, 1),
            ci(&x.collision_failures_per_run, 1.0, 2),
            ci(&x.reachability_failures_per_run, 1.0, 2),
            ci(&x.failures_per_run, 1.0, 2),
            ci(&x.sim_runtime_per_run_s, 1.0, 1),
        )
    };
    for (o, x) in &w.per_object {
        s.push_str(&row(o, x));
    }
    s.push_str(&row("all", w));
    s.push_str("</table>");
    s
}

/// The start of a page headed by `title`, its style sheet inline, up to
/// and with its `<h1>`.
pub(crate) fn page_start(title: &str) -> String {
    format!(
        "<!DOCTYPE html><html lang=en><head><meta charset=utf-8><title>{t}</title><style>{STYLE}</style></head><body><h1>{t}</h1>",
        t = escape(title)
    )
}

/// The page's style sheet.
const STYLE: &str = "body{font-family:system-ui,sans-serif;margin:2em;color:#222;max-width:1200px}\
h1{font-size:1.6em}h2{margin-top:1.6em;border-bottom:1px solid #ccc}\
table{border-collapse:collapse;margin:1em 0}caption{text-align:left;font-weight:bold;padding:.3em 0}\
td,th{border:1px solid #ccc;padding:.3em .6em;text-align:right}td:first-child,th:first-child{text-align:left}\
.ci{color:#777;font-size:.85em}.charts{display:flex;flex-wrap:wrap;gap:1em}\
svg text{font-family:system-ui,sans-serif}.title{font-weight:bold;font-size:14px}.tick{font-size:11px;fill:#444}.value{font-size:11px}\
.surface{font-size:9px;fill:#444;paint-order:stroke;stroke:#fbfaf7;stroke-width:2.5px;stroke-opacity:.85;stroke-linejoin:round}.key{margin-right:1em;white-space:nowrap}.swatch{display:inline-block;width:.9em;height:.9em;margin-right:.3em;vertical-align:middle}\
.tree{font-family:ui-monospace,monospace;font-size:13px}.tree details,.tree .leaf{margin-left:1.2em}.tree summary{cursor:pointer}\
.status.succeeded{color:#2e7d32}.status.failed{color:#c62828;font-weight:bold}.status.evaporated{color:#888}.failure{color:#c62828}.time{color:#777}";

/// The report of `report`, its map drawn on `world` (the scene's initial
/// ground truth). `title` heads the page.
pub fn render(title: &str, report: &ExperimentReport, world: &World) -> String {
    let (w, p) = (&report.without_projection, &report.with_projection);
    let mut s = page_start(title);
    let _ = write!(
        s,
        "<p>{} scenario runs without projection and {} with ({} rollouts per batch, cost function <code>{}</code>), seed {}; {:.1} s wall. Intervals are 95% confidence intervals: Wilson score intervals for rates, and for means per run or per transport seeded bootstrap percentile intervals (1999 resamples), which stay within the range of the data.</p>",
        report.runs,
        report.runs,
        report.rollouts,
        escape(&report.cost),
        report.seed,
        report.wall_s
    );
    s.push_str("<h2>Figure 7: without and with projection</h2><div class=charts>");
    let (grey, blue) = ("#9e9e9e", "#1f77b4");
    s.push_str(&bar_chart(
        "Success rate",
        "% of transports delivered",
        100.0,
        Axis::Percent,
        &[
            Bar {
                group: "",
                label: "without",
                estimate: w.success_rate,
                color: grey,
            },
            Bar {
                group: "",
                label: "with",
                estimate: p.success_rate,
                color: blue,
            },
        ],
    ));
    s.push_str(&bar_chart(
        "Failures per run",
        "failures per run",
        1.0,
        Axis::Fit,
        &[
            Bar {
                group: "collision",
                label: "without",
                estimate: w.collision_failures_per_run,
                color: grey,
            },
            Bar {
                group: "collision",
                label: "with",
                estimate: p.collision_failures_per_run,
                color: blue,
            },
            Bar {
                group: "reachability",
                label: "without",
                estimate: w.reachability_failures_per_run,
                color: grey,
            },
            Bar {
                group: "reachability",
                label: "with",
                estimate: p.reachability_failures_per_run,
                color: blue,
            },
            Bar {
                group: "total",
                label: "without",
                estimate: w.failures_per_run,
                color: grey,
            },
            Bar {
                group: "total",
                label: "with",
                estimate: p.failures_per_run,
                color: blue,
            },
        ],
    ));
    s.push_str("</div><h2>Tables</h2>");
    s.push_str(&summary_table("Averages without projection", w));
    s.push_str(&summary_table("Averages with projection", p));
    let first = &report.first_with;
    let _ = write!(
        s,
        "<h2>Base poses of one run with projection (seed {})</h2>",
        first.seed
    );
    let mut poses = run_poses(first);
    poses.extend(
        base_poses(&report.first_without.tree, PoseSource::Reality)
            .into_iter()
            .filter(|x| x.outcome != "reached"),
    );
    s.push_str(&scene_map(world, &poses));
    let _ = write!(
        s,
        "<p>{} base poses: {} sampled in rollouts, {} driven to, {} chosen; failed runs without projection add their failed poses as squares.</p>",
        poses.len(),
        poses
            .iter()
            .filter(|x| x.source == PoseSource::Rollout)
            .count(),
        poses
            .iter()
            .filter(|x| x.source == PoseSource::Reality)
            .count(),
        poses
            .iter()
            .filter(|x| x.source == PoseSource::Chosen)
            .count(),
    );
    let _ = write!(
        s,
        "<h2>Task tree of that run ({} tasks)</h2>",
        first.tree.len()
    );
    s.push_str(&tree_html(&first.tree));
    s.push_str("</body></html>\n");
    s
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)] // a test that cannot load its assets fails

    use std::collections::BTreeMap;
    use std::path::Path;

    use prospect_fetch_deliver::Scene;
    use prospect_plan_core::TaskTree;

    use super::*;

    fn breakfast() -> Scene {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes/breakfast.toml");
        Scene::load(&path).unwrap()
    }

    /// Per-run counts as the experiment sees them: mostly none, a few many.
    fn skewed(scale: f64) -> Estimate {
        let mut runs = vec![0.0; 17];
        runs.extend([2.0 * scale, 9.0 * scale, 31.0 * scale]);
        Estimate::mean(&runs)
    }

    fn summary(delivered: usize, scale: f64) -> Summary {
        Summary {
            success_rate: Estimate::proportion(delivered, 100),
            failures_per_run: skewed(2.0 * scale),
            collision_failures_per_run: skewed(scale),
            reachability_failures_per_run: skewed(scale),
            all_failures_per_run: skewed(3.0 * scale),
            sim_runtime_per_run_s: Estimate::mean(&[400.0, 410.0, 395.0, 900.0]),
            projection_wall_ms_per_object: None,
            rollouts_per_object: None,
            fidelity: None,
            per_object: BTreeMap::new(),
        }
    }

    fn empty_run(projection: bool) -> ScenarioRun {
        ScenarioRun {
            seed: 1,
            projection,
            transports: Vec::new(),
            sim_time_s: 0.0,
            wall_ms: 0.0,
            tree: TaskTree::from_nodes(Vec::new()),
            projections: Vec::new(),
        }
    }

    fn report() -> ExperimentReport {
        let mut without = summary(84, 1.0);
        without
            .per_object
            .insert("milk".to_owned(), summary(96, 0.2));
        ExperimentReport {
            runs: 20,
            seed: 1,
            rollouts: 4,
            cost: "distance".to_owned(),
            without_projection: without,
            // 100% delivered: the whisker ends at the top of the axis.
            with_projection: summary(100, 0.1),
            with_reprojection: None,
            reprojection_thresholds: None,
            wall_s: 1.0,
            first_without: empty_run(false),
            first_with: empty_run(true),
            runs_without: Vec::new(),
            runs_with: Vec::new(),
        }
    }

    /// The value of attribute `name` in the start tag `tag`.
    fn attr(tag: &str, name: &str) -> f64 {
        let key = format!(" {name}=\"");
        let from = tag.find(&key).expect(name) + key.len();
        let to = from + tag[from..].find('"').expect(name);
        tag[from..to].parse().expect(name)
    }

    /// Every `(start tag, text)` of the elements opened by `open` in `html`.
    fn elements<'a>(html: &'a str, open: &str, close: &str) -> Vec<(&'a str, &'a str)> {
        let mut out = Vec::new();
        let mut rest = html;
        while let Some(i) = rest.find(open) {
            let tag_end = i + rest[i..].find('>').expect("a tag ends");
            let text_end = tag_end + rest[tag_end..].find(close).expect("an element ends");
            out.push((&rest[i..tag_end], &rest[tag_end + 1..text_end]));
            rest = &rest[text_end..];
        }
        out
    }

    #[test]
    fn the_report_draws_no_negative_interval_rates_up_to_100_and_no_overlapping_label() {
        let scene = breakfast();
        let html = render("test", &report(), &scene.initial);

        // Every interval printed lies in the data's range: none below zero.
        let intervals = elements(&html, "<span class=ci>", "</span>");
        assert_eq!(intervals.len(), 3 * 5, "two rows without, one with");
        for (_, text) in &intervals {
            let inner = text.trim_start_matches('[').trim_end_matches(']');
            let (lo, hi) = inner.split_once(", ").expect("[low, high]");
            let (lo, hi): (f64, f64) = (lo.parse().unwrap(), hi.parse().unwrap());
            assert!(0.0 <= lo && lo <= hi, "{text}");
        }
        assert!(html.contains("bootstrap") && !html.contains("normal for means"));

        // The success-rate axis ends at 100%, the failures axis at a round
        // number above the highest whisker.
        let charts = elements(&html, "<figure class=chart>", "</figure>");
        assert_eq!(charts.len(), 2);
        let ticks = |chart: &str| -> Vec<f64> {
            elements(chart, "<text", "</text>")
                .into_iter()
                .filter(|(tag, _)| {
                    tag.contains("class=tick") && tag.contains("text-anchor=\"end\"")
                })
                .map(|(_, t)| t.parse().unwrap())
                .collect()
        };
        assert_eq!(ticks(charts[0].1), [0.0, 25.0, 50.0, 75.0, 100.0]);
        let failures = ticks(charts[1].1);
        let highest = report().without_projection.failures_per_run.ci_high;
        let top = failures.iter().copied().fold(0.0, f64::max);
        assert!(
            top >= highest && top < 2.0 * highest,
            "{failures:?} for {highest}"
        );
        // Whiskers stay between the axis's ends (y 30 to 250 in the chart).
        for (_, chart) in &charts {
            for (tag, _) in elements(chart, "<line class=whisker", "/>") {
                for y in [attr(tag, "y1"), attr(tag, "y2")] {
                    assert!((30.0 - 1e-9..=250.0 + 1e-9).contains(&y), "{tag}");
                }
            }
        }

        // The map names every surface of the scene, no two names overlapping
        // and none on an object.
        let labels: Vec<(String, TextBox)> = elements(&html, "<text", "</text>")
            .into_iter()
            .filter(|(tag, _)| tag.contains("class=surface"))
            .map(|(tag, text)| {
                let b = TextBox::of_text(text, attr(tag, "x"), attr(tag, "y"), LABEL_FONT_PX);
                (text.to_owned(), b)
            })
            .collect();
        let env = scene.initial.statics().environment();
        assert_eq!(labels.len(), env.surfaces().len());
        for sfc in env.surfaces() {
            assert!(labels.iter().any(|(n, _)| *n == sfc.name), "{}", sfc.name);
        }
        let objects: Vec<(f64, f64)> = elements(&html, "<circle class=object", "</circle>")
            .into_iter()
            .map(|(tag, _)| (attr(tag, "cx"), attr(tag, "cy")))
            .collect();
        assert_eq!(objects.len(), scene.initial.statics().objects().len());
        for (i, (a, ba)) in labels.iter().enumerate() {
            for (x, y) in &objects {
                let marker = TextBox {
                    left: x - 4.0,
                    top: y - 4.0,
                    right: x + 4.0,
                    bottom: y + 4.0,
                };
                assert!(
                    !marker.overlaps(ba),
                    "{a} {ba:?} hides the object at ({x}, {y})"
                );
            }
            for (b, bb) in &labels[i + 1..] {
                // Positions are printed to 0.1 px: boxes may touch by that much.
                let shrunk = TextBox {
                    left: ba.left + 0.1,
                    top: ba.top + 0.1,
                    right: ba.right - 0.1,
                    bottom: ba.bottom - 0.1,
                };
                assert!(!shrunk.overlaps(bb), "{a} {ba:?} overlaps {b} {bb:?}");
            }
        }
    }

    #[test]
    fn crowded_labels_move_or_stay_out_but_never_overlap() {
        // Twelve names asked for at one point, near a page edge.
        let names: Vec<String> = (0..12)
            .map(|i| format!("surface_{i}_of_a_long_name"))
            .collect();
        let asked: Vec<(&str, f64, f64)> = names.iter().map(|n| (n.as_str(), 15.0, 40.0)).collect();
        let marker = TextBox {
            left: 140.0,
            top: 20.0,
            right: 160.0,
            bottom: 60.0,
        };
        let placed = place_labels(&asked, &[marker], 9.0, 300.0, 120.0);
        assert!(
            placed.len() >= 5 && placed.len() < asked.len(),
            "{placed:?}"
        );
        // The first is where it was asked for, moved right onto the page.
        assert!(
            placed[0].1 > 15.0 && (placed[0].2 - 40.0).abs() < 1e-9,
            "{placed:?}"
        );
        let boxes: Vec<TextBox> = placed
            .iter()
            .map(|&(t, x, y)| TextBox::of_text(t, x, y, 9.0))
            .collect();
        for (i, a) in boxes.iter().enumerate() {
            assert!(
                a.left >= 0.0 && a.right <= 300.0 && a.top >= 0.0 && a.bottom <= 120.0,
                "{a:?}"
            );
            assert!(!a.overlaps(&marker), "{a:?}");
            for b in &boxes[i + 1..] {
                assert!(!a.overlaps(b), "{a:?} {b:?}");
            }
        }
    }

    /// A domain's class below a class of the legend takes its colour on
    /// the map, and shows by its own name in the tree.
    #[test]
    fn a_domain_class_is_coloured_as_the_paper_s_class_above_it() {
        use prospect_designators::{Designator, Pose};
        use prospect_plan_core::{
            DomainClass, Failure, FailureClass as F, NodeId, TaskTreeBuilder, Timestamp,
        };
        const BASE_ON_RUG: F = F::Domain(&DomainClass::new(
            "base-goal-on-rug",
            &[F::NavigationGoalInCollision],
        ));
        const DRAWER_STUCK: F = F::Domain(&DomainClass::new(
            "drawer-stuck",
            &[F::ManipulationLowLevel],
        ));
        let t = Timestamp::default();
        let mut b = TaskTreeBuilder::new("top-level", t, None);
        for (x, class) in [(1.0, BASE_ON_RUG), (2.0, DRAWER_STUCK)] {
            let pose = Pose::new([x, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]);
            let going = b.create(
                NodeId::ROOT,
                "going",
                Some(Kind::Motion),
                "going",
                Some(Designator::motion("going").with("pose", pose)),
                t,
            );
            b.start(going, t);
            b.fail(going, Failure::new(class, "scripted"), t);
        }
        let tree = b.finish();
        let outcomes: Vec<String> = base_poses(&tree, PoseSource::Rollout)
            .into_iter()
            .map(|p| p.outcome)
            .collect();
        assert_eq!(outcomes, ["navigation-goal-in-collision", "other failure"]);
        let html = tree_html(&tree);
        assert!(
            html.contains("<span class=failure>base-goal-on-rug: scripted</span>"),
            "{html}"
        );
        assert!(
            html.contains("<span class=failure>drawer-stuck: scripted</span>"),
            "{html}"
        );
    }

    #[test]
    fn fitted_axes_end_on_round_numbers() {
        let close =
            |(a, b): (f64, f64), (c, d): (f64, f64)| (a - c).abs() < 1e-9 && (b - d).abs() < 1e-9;
        assert!(
            close(fit_axis(131.0), (150.0, 50.0)),
            "{:?}",
            fit_axis(131.0)
        );
        assert!(
            close(fit_axis(100.0), (100.0, 25.0)),
            "{:?}",
            fit_axis(100.0)
        );
        assert!(close(fit_axis(0.36), (0.4, 0.1)), "{:?}", fit_axis(0.36));
        assert!(close(fit_axis(7.0), (8.0, 2.0)), "{:?}", fit_axis(7.0));
        assert!(close(fit_axis(0.0), (1.0, 0.25)), "{:?}", fit_axis(0.0));
        assert_eq!(tick_label(100.0), "100");
        assert_eq!(tick_label(0.0), "0");
        assert_eq!(tick_label(2.5), "2.5");
    }
}
