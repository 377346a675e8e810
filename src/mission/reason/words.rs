//! Why each event happened, in words: the `Display` of [`Reason`] and [`Stall`], the text the banner,
//! the phase log and the CLI show (the numbers themselves are in `mod.rs`).

use super::{Progress, Reason, Stall, Trigger};
use std::fmt;

impl fmt::Display for Stall {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "leader's goal distance {:.2} m did not fall by {} m over {} ticks (from {:.2} m): APF local minimum or oscillation at ({:.1}, {:.1})",
            self.goal_distance, self.progress, self.window, self.before, self.at.x, self.at.y
        )
    }
}

impl fmt::Display for Reason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Reason::Start {
                agents,
                given,
                tracker,
                shape,
                world_grown,
                box_grown,
                edge_walls,
            } => {
                write!(
                    f,
                    "{agents} AUVs from {} starts; {tracker} forms the {shape} shape at the start",
                    if *given { "given" } else { "random" }
                )?;
                if let Some((a, b)) = box_grown {
                    write!(
                        f,
                        "; the start box grew from {:.1} × {:.1} m to {:.1} × {:.1} m, away from the goal, to give each AUV room to start in",
                        a.x, a.y, b.x, b.y
                    )?;
                }
                if let Some((a, b)) = world_grown {
                    let span = |b: &crate::geometry::Bounds| {
                        format!(
                            "x {:.0} to {:.0}, y {:.0} to {:.0} m",
                            b.min.x, b.max.x, b.min.y, b.max.y
                        )
                    };
                    write!(
                        f,
                        "; the world grew from {} to {} to hold them at the start and the formation at the goal",
                        span(a),
                        span(b)
                    )?;
                }
                if *edge_walls > 0 {
                    write!(
                        f,
                        "; its old edge stays a wall beside the obstacles at it ({edge_walls} wall{} added), so a wall drawn to the edge still closes the way",
                        if *edge_walls == 1 { "" } else { "s" }
                    )?;
                }
                Ok(())
            }
            Reason::Converged {
                what,
                shape,
                max_error,
                eps,
                ticks,
            } => {
                write!(
                    f,
                    "max error {max_error:.3} m < eps = {eps:.2} m for {ticks} ticks: "
                )?;
                match what {
                    Progress::Formed => write!(f, "the {shape} shape has formed"),
                    Progress::LineFormed => write!(f, "the {shape} has formed"),
                    Progress::Restored => write!(f, "the {shape} shape is restored"),
                }
            }
            Reason::Collapse {
                obstacle,
                obstacle_kind,
                distance,
                q_star,
                corridor,
                width,
                lanes,
            } => {
                match (obstacle, obstacle_kind) {
                    (Some(j), Some(kind)) => write!(
                        f,
                        "leader {distance:.1} m from obstacle {j} ({kind}) {} Q* = {q_star} m",
                        if distance <= q_star { "≤" } else { ">" }
                    )?,
                    _ => write!(f, "no obstacle near the leader")?,
                }
                if corridor.is_none() {
                    write!(f, "; free width {width:.1} m ahead")?;
                }
                if let Some(c) = corridor {
                    write!(
                        f,
                        "; corridor {:.1} m {} formation {:.1} m + margin {} m",
                        c.width,
                        if c.too_narrow() { "<" } else { "≥" },
                        c.formation,
                        c.margin
                    )?;
                }
                match lanes {
                    0 | 1 => f.write_str(" → line"),
                    k => write!(f, " → column of {k} lanes"),
                }
            }
            Reason::Restore {
                distance,
                threshold,
                ticks,
                shape,
            } => {
                match distance {
                    Some(d) => write!(f, "leader {d:.1} m from the nearest obstacle")?,
                    None => f.write_str("leader clear of obstacles")?,
                }
                write!(
                    f,
                    " > Q* + hysteresis = {threshold} m for {ticks} ticks and every AUV past the obstacles → {shape}"
                )
            }
            Reason::RestoreAtGoal {
                tolerance,
                all_past,
                shape,
            } => write!(
                f,
                "leader at the goal (within {tolerance} m) with the formation in line and {} → {shape}",
                if *all_past {
                    "every AUV past the obstacles"
                } else {
                    "the line formed behind it"
                }
            ),
            Reason::Arrived {
                tolerance,
                eps,
                ticks,
                unsafe_way,
            } => {
                write!(
                    f,
                    "leader key point at the goal (within {tolerance} m), every error below eps = {eps:.2} m for {ticks} ticks"
                )?;
                let Some(u) = unsafe_way else { return Ok(()) };
                let mut how = Vec::new();
                if u.collisions > 0 {
                    how.push(format!(
                        "{} AUV-ticks of collision (least clearance {:.3} m, hull r_auv = {} m)",
                        u.collisions, u.min_clearance, u.auv_radius
                    ));
                }
                if u.auv_contacts > 0 {
                    how.push(format!(
                        "{} AUV-ticks of hull contact (least separation {:.3} m, 2·r_auv = {} m)",
                        u.auv_contacts,
                        u.min_separation,
                        2.0 * u.auv_radius
                    ));
                }
                write!(f, ", but not safely: {}", how.join(", "))
            }
            Reason::Escape {
                stall,
                escape,
                of,
                sub_goal,
            } => write!(
                f,
                "{stall}; escape {escape}/{of}: virtual sub-goal ({:.1}, {:.1})",
                sub_goal.x, sub_goal.y
            ),
            Reason::NextSubGoal { sub_goal } => write!(
                f,
                "sub-goal reached but the goal is still hidden: next sub-goal ({:.1}, {:.1})",
                sub_goal.x, sub_goal.y
            ),
            Reason::SubGoalDone { reached, window } => {
                if *reached {
                    f.write_str("sub-goal reached; heading for the goal again")
                } else {
                    write!(
                        f,
                        "sub-goal not reached in {window} ticks; heading for the goal again"
                    )
                }
            }
            Reason::Timeout {
                max_ticks,
                goal_distance,
                behind,
                farthest,
                eps,
                converge_ticks,
            } => {
                write!(
                    f,
                    "{max_ticks} ticks without arriving: leader key point {goal_distance:.1} m from the goal; "
                )?;
                if farthest.is_empty() {
                    return write!(
                        f,
                        "every AUV within eps = {eps:.2} m of its key point (arrival asks for that, with the leader at the goal, for {converge_ticks} ticks in a row)"
                    );
                }
                write!(f, "{behind} AUVs farther than eps = {eps:.2} m from their key points:")?;
                for (k, (i, e)) in farthest.iter().enumerate() {
                    write!(f, "{} AUV {i} {e:.2} m", if k == 0 { "" } else { "," })?;
                }
                if *behind > farthest.len() {
                    write!(f, " and {} more", behind - farthest.len())?;
                }
                Ok(())
            }
            Reason::Route {
                trigger,
                corners,
                length,
                at,
                path,
                progress,
            } => {
                let why = match trigger {
                    Trigger::Stall => "the field trapped the leader",
                    Trigger::Oscillation => "the leader oscillated",
                    Trigger::Edit => "the world changed",
                    Trigger::Late => "a corner was not reached in time",
                };
                write!(
                    f,
                    "{why} at ({:.1}, {:.1}) (path {path:.1} m for {progress:.1} m of progress): a route for the line, {corners} corners, {length:.1} m",
                    at.x, at.y
                )
            }
            Reason::RouteDone => f.write_str("route followed; heading for the goal"),
            Reason::Unreachable {
                need,
                gap,
                at,
                obstacles,
                edge,
            } => {
                let by = if *edge {
                    format!("between obstacle {} and the world's edge", obstacles.0)
                } else if obstacles.0 == obstacles.1 {
                    format!("at obstacle {}", obstacles.0)
                } else {
                    format!("between obstacles {} and {}", obstacles.0, obstacles.1)
                };
                write!(
                    f,
                    "no route to the goal even in line: the widest way narrows to {gap:.2} m at ({:.1}, {:.1}) {by}, and the line needs {need:.2} m",
                    at.x, at.y
                )
            }
            Reason::Reopened => f.write_str("the world changed: the run goes on"),
            Reason::Detour {
                auv,
                error,
                corners,
            } => write!(
                f,
                "AUV {auv} made no progress, {error:.1} m from its key point: a route of its own, {corners} corners"
            ),
            Reason::NoDetour { auv, error, hull } => write!(
                f,
                "AUV {auv} made no progress, {error:.1} m from its key point, and no way there keeps its hull ({hull:.2} m) clear"
            ),
            Reason::KeyPointsMoved {
                obstacle,
                obstacle_kind,
                moved,
                edge,
                clearance,
            } => {
                match (obstacle, obstacle_kind) {
                    (Some(j), Some(kind)) => write!(
                        f,
                        "{moved} key points moved out of obstacle {j} ({kind}) and the others' way, to {clearance:.2} m from every obstacle"
                    )?,
                    _ => write!(f, "{moved} key points moved in from the world's edge and out of the others' way")?,
                }
                match *edge {
                    0 => Ok(()),
                    e if e == *moved => Ok(()),
                    e => write!(f, "; {e} of them in from the world's edge"),
                }
            }
            Reason::LeftBehind { auv, error, tries } => write!(
                f,
                "AUV {auv} cannot reach its key point at the goal: {tries} tries in a row brought it no closer ({error:.1} m away)"
            ),
            Reason::NotFormed {
                auv,
                error,
                ticks,
                progress,
            } => write!(
                f,
                "the shape did not form: the AUVs' summed distance to their key points fell by less than {progress:.1} m (stall_progress for each AUV not yet within eps) over {ticks} ticks (the farthest, AUV {auv}, {error:.2} m from its key point)"
            ),
            Reason::DetourDone { auv, error } => {
                write!(f, "AUV {auv} back with the formation ({error:.1} m from its key point)")
            }
            Reason::Wait { auv, error, bound } => write!(
                f,
                "the formation waits: AUV {auv} is {error:.1} m from its key point (> {bound} m)"
            ),
            Reason::WaitOver => f.write_str("every AUV within the bound again: the formation goes on"),
            Reason::Failed { auv, at, led, left } => write!(
                f,
                "AUV {auv} failed at ({:.1}, {:.1}){}: it stops there, an obstacle to the others; the formation re-forms for {left}",
                at.x,
                at.y,
                if *led { ", the leader" } else { "" }
            ),
            Reason::NewLeader { from, to, distance } => write!(
                f,
                "AUV {to} leads now (AUV {from} failed): the live AUV nearest the leader key point, {distance:.1} m from it"
            ),
            Reason::Overpowered {
                auv,
                at,
                speed,
                v_max,
            } => write!(
                f,
                "the current at AUV {auv} ({:.1}, {:.1}) runs at {speed:.3} m/tick, faster than it can move through the water (v_max = {v_max} m/tick): it cannot hold its place",
                at.x, at.y
            ),
            Reason::RunInto {
                obstacle,
                auv,
                speed,
                v_max,
            } => write!(
                f,
                "obstacle {obstacle} ran into AUV {auv}: it moves at {speed:.2} m/tick{}",
                if speed > v_max {
                    format!(", faster than an AUV can flee (v_max = {v_max} m/tick)")
                } else {
                    String::new()
                }
            ),
            Reason::Stalled {
                stall,
                escape_on,
                tried,
            } => {
                if *escape_on {
                    write!(f, "{stall}; {tried} escapes tried, no free sub-goal left")
                } else {
                    write!(f, "{stall}; escape is off")
                }
            }
        }
    }
}
