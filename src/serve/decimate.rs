//! What a page is sent of a long run: a bounded number of samples per series that keeps
//! each series' envelope (the least and the greatest value of every bucket of samples), and
//! a bounded number of latched intervals (intervals closer than a bucket merged). A plot of
//! at most a few thousand pixels across shows the same lines; the downloads keep every sample.
//!
//! ```
//! use wecstudy::serve::decimate::envelope;
//! let t: Vec<f64> = (0..10_000).map(|i| i as f64).collect();
//! let x: Vec<f64> = t.iter().map(|t| (t * 0.37).sin()).collect();
//! let out = envelope(&[("t", &t), ("x", &x)], 1_000);
//! assert!(out[0].1.len() <= 1_000);
//! let max = out[1].1.iter().cloned().fold(f64::MIN, f64::max);
//! assert_eq!(max, x.iter().cloned().fold(f64::MIN, f64::max)); // the peak is kept
//! ```

/// The columns (the first is time) cut to at most `max_points` rows: unchanged when they
/// are that short; else in buckets of consecutive samples, each giving two rows — at the
/// bucket's first time every other column's least value, at its last time the greatest.
pub fn envelope<'a>(cols: &[(&'a str, &[f64])], max_points: usize) -> Vec<(&'a str, Vec<f64>)> {
    let n = cols.first().map_or(0, |(_, v)| v.len());
    if n <= max_points || max_points < 2 {
        return cols.iter().map(|(c, v)| (*c, v.to_vec())).collect();
    }
    let buckets = max_points / 2;
    let edge = |b: usize| b * n / buckets;
    cols.iter()
        .enumerate()
        .map(|(k, (c, v))| {
            let mut out = Vec::with_capacity(2 * buckets);
            for b in 0..buckets {
                let (lo, hi) = (edge(b), edge(b + 1));
                let part = &v[lo..hi.min(v.len())];
                if part.is_empty() {
                    continue;
                }
                if k == 0 {
                    out.push(part[0]);
                    out.push(part[part.len() - 1]);
                } else {
                    // NaN (a column without a value there) stays NaN: min/max skip it.
                    let min = part.iter().cloned().fold(f64::NAN, f64::min);
                    let max = part.iter().cloned().fold(f64::NAN, f64::max);
                    out.push(min);
                    out.push(max);
                }
            }
            (*c, out)
        })
        .collect()
}

/// `intervals` (sorted, disjoint) cut to at most about `max` by merging those whose gap is
/// less than the span over `max`, doubling that gap until they fit.
pub fn merge_intervals(intervals: &[(f64, f64)], max: usize) -> Vec<(f64, f64)> {
    if intervals.len() <= max || max == 0 {
        return intervals.to_vec();
    }
    let span = intervals[intervals.len() - 1].1 - intervals[0].0;
    let mut gap = span / max as f64;
    loop {
        let mut out: Vec<(f64, f64)> = Vec::new();
        for &(a, b) in intervals {
            match out.last_mut() {
                Some(last) if a - last.1 < gap => last.1 = last.1.max(b),
                _ => out.push((a, b)),
            }
        }
        if out.len() <= max || gap.is_nan() || gap >= span {
            return out;
        }
        gap *= 2.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_short_series_is_sent_whole() {
        let t = [0.0, 1.0, 2.0];
        let x = [5.0, -1.0, 3.0];
        let out = envelope(&[("t", &t), ("x", &x)], 10);
        assert_eq!(out[1].1, x.to_vec());
    }

    #[test]
    fn a_long_series_keeps_its_envelope_within_the_bound() {
        let n = 1_000_003;
        let t: Vec<f64> = (0..n).map(|i| i as f64 * 0.1).collect();
        let x: Vec<f64> = t
            .iter()
            .map(|t| (t * 1.3).sin() * (1.0 + t / 1e5))
            .collect();
        let out = envelope(&[("t", &t), ("x", &x)], 4_000);
        assert!(out[0].1.len() <= 4_000 && out[1].1.len() == out[0].1.len());
        let fold = |v: &[f64], f: fn(f64, f64) -> f64, i: f64| v.iter().cloned().fold(i, f);
        assert_eq!(
            fold(&out[1].1, f64::max, f64::MIN),
            fold(&x, f64::max, f64::MIN)
        );
        assert_eq!(
            fold(&out[1].1, f64::min, f64::MAX),
            fold(&x, f64::min, f64::MAX)
        );
        assert_eq!(out[0].1[0], 0.0);
        assert_eq!(*out[0].1.last().unwrap(), t[n - 1]);
        assert!(
            out[0].1.windows(2).all(|w| w[0] <= w[1]),
            "time stays sorted"
        );
    }

    #[test]
    fn many_latched_intervals_merge_to_the_bound_and_cover_the_same_span() {
        let iv: Vec<(f64, f64)> = (0..100_000)
            .map(|i| (i as f64 * 4.0, i as f64 * 4.0 + 1.5))
            .collect();
        let out = merge_intervals(&iv, 2_000);
        assert!(out.len() <= 2_000, "{}", out.len());
        assert_eq!(out[0].0, 0.0);
        assert_eq!(out.last().unwrap().1, iv.last().unwrap().1);
    }
}
