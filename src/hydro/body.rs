//! One body out of a multi-body dataset (WEC-Sim's RM3 float and spar, an OSWEC flap and its
//! base): the body's own six modes kept, the other bodies held fixed — their modes and the
//! coupling terms between the bodies dropped, and said so in a check, with the size of what
//! was dropped.
//!
//! ```no_run
//! use wecstudy::hydro::{HydroData, LoadOptions};
//! # fn main() -> wecstudy::Result<()> {
//! let float = HydroData::load_body("rm3.out", &LoadOptions::default(), Some("float"))?;
//! let spar = HydroData::load_body("rm3.out", &LoadOptions::default(), Some("2"))?;
//! # Ok(()) }
//! ```
//!
//! WAMIT numbers the modes of body k (1-based) 6(k − 1) + 1 … 6k. Holding the others fixed is
//! the model of a base fixed to the sea bed or a spar held by its mooring; for two bodies
//! that move together or against each other it is not, and the check's detail gives the
//! largest dropped coupling of B relative to the diagonal so that the user can judge.

use std::collections::BTreeMap;

use nalgebra::DMatrix;

use super::{Check, Dof};
use crate::{Error, Result};

/// The modes of one body: WAMIT's numbers `offset + 1 … offset + 6`.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyChoice {
    /// 1-based body number.
    pub number: usize,
    /// Its name in the source (a mesh file's stem), when the source names its bodies.
    pub name: Option<String>,
    /// How many bodies the source holds.
    pub count: usize,
    /// Their names, in order (empty when the source names none).
    pub names: Vec<String>,
}

impl BodyChoice {
    /// 6(number − 1): what is subtracted from a mode number of this body to make it 1–6.
    pub fn offset(&self) -> usize {
        6 * (self.number - 1)
    }
    /// Whether WAMIT mode `m` is this body's.
    pub fn owns(&self, m: usize) -> bool {
        m > self.offset() && m <= self.offset() + 6
    }
}

/// Which body of `count` (named `names`, possibly empty) the user's `want` (a name or a
/// 1-based number) is; `None` keeps a single-body source as it is. An error, listing the
/// bodies, when a multi-body source is read without a choice or the choice names none of
/// them, or when there are more modes than six per body (generalized modes, not modelled).
/// `file` and `max_mode` (the highest mode number in it) are for the messages; `listed`
/// says the source lists its bodies (a `.out`), else `count` was inferred from the modes.
pub fn choose(
    want: Option<&str>,
    count: usize,
    names: &[String],
    file: &str,
    max_mode: usize,
    listed: bool,
) -> Result<Option<BodyChoice>> {
    if max_mode > 6 * count {
        return Err(Error::file(
            file,
            format!(
                "modes up to {max_mode} for {count} bod{}: generalized modes (beyond the six rigid-body modes of each body) are not modelled; run the BEM without them",
                if count == 1 { "y" } else { "ies" }
            ),
        ));
    }
    let listing = || {
        (1..=count)
            .map(|k| match names.get(k - 1) {
                Some(n) => format!("{k} `{n}` (modes {}–{})", 6 * k - 5, 6 * k),
                None => format!("{k} (modes {}–{})", 6 * k - 5, 6 * k),
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    let Some(want) = want.map(str::trim) else {
        if count > 1 {
            return Err(Error::file(
                file,
                format!(
                    "{count} bodies{}: {}; model one with `device.body = \"<name or number>\"` (`--body` on the command line): the others are then held fixed",
                    if listed {
                        String::new()
                    } else {
                        format!(
                            " (modes up to {max_mode}, 6 per body; if these are one body's generalized modes instead, they are not modelled)"
                        )
                    },
                    listing()
                ),
            ));
        }
        return Ok(None);
    };
    let by_name = names.iter().position(|n| n.eq_ignore_ascii_case(want));
    let number = match (by_name, want.parse::<usize>()) {
        (Some(k), _) => k + 1,
        (None, Ok(k)) if (1..=count).contains(&k) => k,
        _ => {
            return Err(Error::invalid(
                "device.body",
                format!("`{want}` is none of the bodies of {file}: {}", listing()),
            ));
        }
    };
    Ok(Some(BodyChoice {
        number,
        name: names.get(number - 1).cloned(),
        count,
        names: names.to_vec(),
    }))
}

/// The WAMIT mode number of `dof` of body `body` (1-based): 6(body − 1) + 1 … 6 body. The
/// readers of the other formats number their bodies' modes so, for [`dropped_check`].
pub fn mode_number(body: usize, dof: Dof) -> usize {
    6 * (body - 1) + dof.wamit()
}

/// The check that says what choosing `choice` dropped, from the damping over every body's
/// modes: `damping[k]` at the k-th frequency, its rows and columns the modes `modes` (WAMIT
/// numbers, [`mode_number`]).
pub fn dropped_check(choice: &BodyChoice, modes: &[usize], damping: &[DMatrix<f64>]) -> Check {
    let mut b: BTreeMap<(usize, usize), Vec<f64>> = BTreeMap::new();
    for m in damping {
        for (r, &i) in modes.iter().enumerate() {
            for (c, &j) in modes.iter().enumerate() {
                if let Some(&v) = m.get((r, c)) {
                    b.entry((i, j)).or_default().push(v);
                }
            }
        }
    }
    Check {
        name: "one body of several".into(),
        passed: true,
        fatal: false,
        detail: dropped_detail(choice, &b),
    }
}

/// The bodies a set of WAMIT mode numbers spans (6 modes each).
pub fn count_from_modes(max_mode: usize) -> usize {
    max_mode.div_ceil(6).max(1)
}

/// The detail of the check that says what was dropped: the body kept, the others, and the
/// largest coupling max_ω |B_ij| / √(max B_ii · max B_jj) between a kept mode i and a dropped
/// one j (`b`: damping by (i, j) mode pair over the frequencies).
pub fn dropped_detail(choice: &BodyChoice, b: &BTreeMap<(usize, usize), Vec<f64>>) -> String {
    let peak = |i: usize, j: usize| {
        b.get(&(i, j))
            .map_or(0.0, |v| v.iter().fold(0.0f64, |a, x| a.max(x.abs())))
    };
    let mut worst = (0.0f64, 0, 0);
    for &(i, j) in b.keys() {
        if choice.owns(i) && !choice.owns(j) {
            let d = (peak(i, i) * peak(j, j)).sqrt();
            if d > 0.0 && peak(i, j) / d > worst.0 {
                worst = (peak(i, j) / d, i, j);
            }
        }
    }
    let name = choice
        .name
        .as_ref()
        .map_or(String::new(), |n| format!(" `{n}`"));
    if choice.count == 1 {
        return format!("body 1{name} of 1: the file's only body, nothing dropped");
    }
    if worst.1 == worst.2 {
        // No coupling to another body has any damping in the file.
        return format!(
            "body {}{name} of {}: the other bodies held fixed, their modes dropped; no damping couples them to this body in the file",
            choice.number, choice.count
        );
    }
    format!(
        "body {}{name} of {}: the other bodies held fixed, their modes and the couplings to them dropped; largest dropped coupling max|B_ij|/√(max B_ii max B_jj) = {:.3} (modes {} and {})",
        choice.number, choice.count, worst.0, worst.1, worst.2
    )
}
