//! [`Region`]: the region of a piecewise-affine system switched on a scalar output
//! crossing a band.

/// The region of a piecewise-affine system `ẋ = A_r x + b_r` switched on a scalar output
/// `α = c·x` crossing the band `[lower, upper] = [centre − half_width, centre + half_width]`:
///
/// * [`Region::Lower`]: below the band, `α < lower`;
/// * [`Region::Gap`]: inside it, `lower ≤ α ≤ upper` (both edges belong to the gap);
/// * [`Region::Upper`]: above it, `α > upper`.
///
/// Below and above are in the sense of increasing `α`, whatever `α` is: for a pitch angle
/// measured nose up (the freeplay of `freeplay-core`, the band its gap `α_c ± s`), `Upper`
/// is nose up beyond the gap and `Lower` nose down beyond it.
///
/// [`Region::index`] (`[Lower, Gap, Upper]` = `0, 1, 2`, the order of [`Region::ALL`])
/// picks `A_r` and `b_r` out of the per-region arrays (e.g. [`DeadBand`](crate::DeadBand)'s
/// `a` and `b`). Neighbouring regions are `Lower`–`Gap` (through the lower edge) and
/// `Gap`–`Upper` (through the upper edge).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Region {
    /// Below the band: `α < centre − half_width`.
    Lower,
    /// Inside the band: `|α − centre| ≤ half_width`.
    Gap,
    /// Above the band: `α > centre + half_width`.
    Upper,
}

impl Region {
    /// The regions in [`Region::index`] order: `[Lower, Gap, Upper]`.
    pub const ALL: [Region; 3] = [Region::Lower, Region::Gap, Region::Upper];

    /// The index of the region's `A_r`, `b_r`: `Lower` 0, `Gap` 1, `Upper` 2.
    #[inline(always)]
    pub fn index(self) -> usize {
        match self {
            Region::Lower => 0,
            Region::Gap => 1,
            Region::Upper => 2,
        }
    }

    /// The region of `alpha` for the band `lower ≤ α ≤ upper` (the edges belong to the
    /// gap).
    #[inline(always)]
    pub fn of(alpha: f64, lower: f64, upper: f64) -> Region {
        if alpha > upper {
            Region::Upper
        } else if alpha < lower {
            Region::Lower
        } else {
            Region::Gap
        }
    }

    /// The band edge between this region and its neighbour `other`: `upper` when either
    /// is [`Region::Upper`], `lower` otherwise.
    #[inline(always)]
    pub fn edge_between(self, other: Region, lower: f64, upper: f64) -> f64 {
        if self == Region::Upper || other == Region::Upper {
            upper
        } else {
            lower
        }
    }

    /// How many ways out of the region there are: two from `Gap`, one from `Lower` and
    /// `Upper`.
    #[inline(always)]
    pub fn exit_count(self) -> usize {
        match self {
            Region::Gap => 2,
            Region::Lower | Region::Upper => 1,
        }
    }

    /// Exit `k` of the region (`k < exit_count()`; a larger `k` gives the last one), the
    /// rising one first: from `Gap`, 0 rises through `upper` into `Upper` and 1 falls
    /// through `lower` into `Lower`; from `Upper`, α falls through `upper` into `Gap`; from
    /// `Lower`, it rises through `lower` into `Gap`.
    #[inline(always)]
    pub fn exit(self, k: usize, lower: f64, upper: f64) -> Exit {
        let (rising, edge, to) = match (self, k) {
            (Region::Gap, 0) => (true, upper, Region::Upper),
            (Region::Gap, _) => (false, lower, Region::Lower),
            (Region::Upper, _) => (false, upper, Region::Gap),
            (Region::Lower, _) => (true, lower, Region::Gap),
        };
        Exit { rising, edge, to }
    }

    /// The exits of the region in order ([`Region::exit`] `0 … exit_count() − 1`).
    #[inline(always)]
    pub fn exits(self, lower: f64, upper: f64) -> impl Iterator<Item = Exit> {
        (0..self.exit_count()).map(move |k| self.exit(k, lower, upper))
    }

    /// Where `α` leaves this region rising: `Lower` → `Gap` through `lower`, `Gap` →
    /// `Upper` through `upper`; none from `Upper`.
    pub fn rising_exit(self, lower: f64, upper: f64) -> Option<Exit> {
        self.exits(lower, upper).find(|exit| exit.rising)
    }

    /// Where `α` leaves this region falling: `Upper` → `Gap` through `upper`, `Gap` →
    /// `Lower` through `lower`; none from `Lower`.
    pub fn falling_exit(self, lower: f64, upper: f64) -> Option<Exit> {
        self.exits(lower, upper).find(|exit| !exit.rising)
    }
}

/// A way out of a [`Region`]: `α` crossing the band edge `edge` rising or falling, into the
/// region `to`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exit {
    /// Whether `α` leaves rising (through the region's upper boundary).
    pub rising: bool,
    /// The band edge crossed.
    pub edge: f64,
    /// The region entered.
    pub to: Region,
}

impl Exit {
    /// The guard of the exit, non-negative in the region left and zero on the edge:
    /// `edge − α` rising, `α − edge` falling.
    #[inline(always)]
    pub fn guard(&self, alpha: f64) -> f64 {
        if self.rising {
            self.edge - alpha
        } else {
            alpha - self.edge
        }
    }

    /// The derivative of [`Exit::guard`] in `α`: `−1` rising, `+1` falling.
    #[inline(always)]
    pub fn sign(&self) -> f64 {
        if self.rising {
            -1.0
        } else {
            1.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The edges belong to the gap; the index is the position in `ALL`; the exits go to
    /// the neighbours through the edge between them.
    #[test]
    fn regions_of_a_band() {
        let (lower, upper) = (-0.5, 1.5);
        assert_eq!(Region::of(lower, lower, upper), Region::Gap);
        assert_eq!(Region::of(upper, lower, upper), Region::Gap);
        assert_eq!(Region::of(1.5 + 1e-15, lower, upper), Region::Upper);
        assert_eq!(Region::of(-0.5 - 1e-15, lower, upper), Region::Lower);
        for (i, r) in Region::ALL.into_iter().enumerate() {
            assert_eq!(r.index(), i);
        }
        let exits = |r: Region| {
            r.exits(lower, upper)
                .map(|e| (e.rising, e.edge, e.to))
                .collect::<Vec<_>>()
        };
        assert_eq!(exits(Region::Lower), [(true, lower, Region::Gap)]);
        assert_eq!(
            exits(Region::Gap),
            [(true, upper, Region::Upper), (false, lower, Region::Lower)]
        );
        assert_eq!(exits(Region::Upper), [(false, upper, Region::Gap)]);
        for r in Region::ALL {
            for exit in r.exits(lower, upper) {
                assert_eq!(exit.edge, r.edge_between(exit.to, lower, upper));
            }
            assert_eq!(r.exits(lower, upper).count(), r.exit_count());
        }
        assert_eq!(
            Region::Gap.falling_exit(lower, upper),
            Region::Gap.exits(lower, upper).nth(1)
        );
        assert_eq!(Region::Upper.rising_exit(lower, upper), None);
        assert_eq!(Region::Lower.falling_exit(lower, upper), None);
        let exit = Region::Gap.rising_exit(lower, upper).unwrap();
        assert_eq!((exit.guard(1.0), exit.sign()), (0.5, -1.0));
    }
}
