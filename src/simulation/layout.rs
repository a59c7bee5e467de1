//! Where each part of a PTO system's state sits: the buoy's q, q̇ and radiation states z
//! (see [`super::buoy`]), then the PTO's own states, then the energy accumulators (integrated
//! quadratures outside error control), as named ranges instead of offset arithmetic.
//!
//! ```
//! use wecstudy::simulation::layout::StateLayout;
//! // surge + heave, 5 radiation states, 4 PTO states, 13 accumulators
//! let l = StateLayout::new(2, 1, 5, 4, 13);
//! assert_eq!((l.q(), l.v(), l.z()), (0..2, 2..4, 4..9));
//! assert_eq!((l.pto(), l.acc()), (9..13, 13..26));
//! assert_eq!((l.heave(), l.heave_velocity(), l.dim()), (1, 3, 26));
//! assert_eq!(l.error_controlled(), 13);
//! ```

use std::ops::Range;

/// The state layout `[q | q̇ | z | PTO states | accumulators]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StateLayout {
    n: usize,
    heave: usize,
    nz: usize,
    n_pto: usize,
    n_acc: usize,
}

impl StateLayout {
    /// `n` DOFs (heave the `heave`-th), `nz` radiation states, `n_pto` PTO states and `n_acc`
    /// accumulators.
    pub fn new(n: usize, heave: usize, nz: usize, n_pto: usize, n_acc: usize) -> StateLayout {
        StateLayout {
            n,
            heave,
            nz,
            n_pto,
            n_acc,
        }
    }

    /// Number of DOFs.
    pub fn n_dofs(&self) -> usize {
        self.n
    }

    /// The displacements q.
    pub fn q(&self) -> Range<usize> {
        0..self.n
    }

    /// The velocities q̇.
    pub fn v(&self) -> Range<usize> {
        self.n..2 * self.n
    }

    /// The radiation states z.
    pub fn z(&self) -> Range<usize> {
        2 * self.n..2 * self.n + self.nz
    }

    /// The PTO's own states.
    pub fn pto(&self) -> Range<usize> {
        let s = self.z().end;
        s..s + self.n_pto
    }

    /// The energy accumulators.
    pub fn acc(&self) -> Range<usize> {
        let s = self.pto().end;
        s..s + self.n_acc
    }

    /// Index of heave's displacement.
    pub fn heave(&self) -> usize {
        self.heave
    }

    /// Index of heave's velocity.
    pub fn heave_velocity(&self) -> usize {
        self.n + self.heave
    }

    /// The buoy's part, q, q̇ and z ([`super::buoy::Buoy::dim`]).
    pub fn buoy_dim(&self) -> usize {
        self.z().end
    }

    /// The states under error control (all but the accumulators).
    pub fn error_controlled(&self) -> usize {
        self.acc().start
    }

    /// The whole state's length.
    pub fn dim(&self) -> usize {
        self.acc().end
    }
}
