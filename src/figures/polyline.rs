//! The polylines a line figure draws (`figures::line`, crate-internal): thinned to what a
//! pixel can show ([`min_max_decimate`]), and cut where a thick line's join would misdraw
//! ([`split_at_sharp_turns`]). Their tests below show their use.

/// Keeps, of every bucket of consecutive points spanning 1/`width` of the x range, the first,
/// lowest, highest and last points in order: the drawn line looks the same at `width` pixels
/// but has at most ~4 points a pixel. Short runs are returned as they are.
pub(crate) fn min_max_decimate(run: &[(f64, f64)], width: usize) -> Vec<(f64, f64)> {
    let width = width.max(1);
    if run.len() <= 2 * width {
        return run.to_vec();
    }
    let (x0, x1) = (run[0].0, run[run.len() - 1].0);
    if x1.is_nan() || x0.is_nan() || x1 <= x0 {
        return run.to_vec();
    }
    let bucket = |x: f64| (((x - x0) / (x1 - x0)) * width as f64).floor() as i64;
    let mut out = Vec::with_capacity(4 * width + 2);
    let mut start = 0;
    while start < run.len() {
        let b = bucket(run[start].0);
        let mut end = start + 1;
        while end < run.len() && bucket(run[end].0) == b {
            end += 1;
        }
        let chunk = &run[start..end];
        let (mut lo, mut hi) = (0, 0);
        for (k, p) in chunk.iter().enumerate() {
            if p.1 < chunk[lo].1 {
                lo = k;
            }
            if p.1 > chunk[hi].1 {
                hi = k;
            }
        }
        let mut keep = vec![0, lo, hi, chunk.len() - 1];
        keep.sort_unstable();
        keep.dedup();
        out.extend(keep.into_iter().map(|k| chunk[k]));
        start = end;
    }
    out
}

/// Splits a polyline where it turns back by more than 90° on the image (`px`: data to
/// pixels), so that no join is that sharp: plotters joins a thick line's segments with
/// miters, and the miter of a near-reversal shoots far past the chart on the bitmap
/// (plotters issue #549; the SVG is unaffected). The pieces share their end points.
pub(crate) fn split_at_sharp_turns(
    run: Vec<(f64, f64)>,
    px: impl Fn(&(f64, f64)) -> (i32, i32),
) -> Vec<Vec<(f64, f64)>> {
    let pix: Vec<(i64, i64)> = run
        .iter()
        .map(|p| {
            let (x, y) = px(p);
            (i64::from(x), i64::from(y))
        })
        .collect();
    let mut pieces = Vec::new();
    let mut start = 0;
    // the last segment of non-zero length on the image, as a pixel vector
    let mut last: Option<(i64, i64)> = None;
    for i in 1..run.len() {
        let d = (pix[i].0 - pix[i - 1].0, pix[i].1 - pix[i - 1].1);
        if d == (0, 0) {
            continue;
        }
        if let Some(l) = last
            && l.0 * d.0 + l.1 * d.1 < 0
        {
            pieces.push(run[start..i].to_vec());
            start = i - 1;
        }
        last = Some(d);
    }
    pieces.push(run[start..].to_vec());
    pieces
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_polyline_is_split_exactly_where_it_turns_back_and_keeps_every_point() {
        let px = |p: &(f64, f64)| (p.0 as i32, -(p.1 as i32));
        // a step up then a slow decay (the brake power's shape): one sharp turn at the top
        let step = vec![
            (0.0, 0.0),
            (1.0, 0.0),
            (1.0, 100.0),
            (2.0, 90.0),
            (3.0, 80.0),
        ];
        let pieces = split_at_sharp_turns(step.clone(), px);
        assert_eq!(pieces, vec![step[..3].to_vec(), step[2..].to_vec()]);
        // a smooth arch turns by less than 90° at every point: one piece
        let arch: Vec<(f64, f64)> = (0..=40)
            .map(|i| {
                (
                    10.0 * i as f64,
                    100.0 * (i as f64 / 40.0 * std::f64::consts::PI).sin(),
                )
            })
            .collect();
        assert_eq!(split_at_sharp_turns(arch.clone(), px), vec![arch]);
        // a zigzag: a piece per stroke, consecutive pieces sharing their end point
        let zig: Vec<(f64, f64)> = (0..6).map(|i| (i as f64, 50.0 * (i % 2) as f64)).collect();
        let pieces = split_at_sharp_turns(zig.clone(), px);
        assert_eq!(pieces.len(), 5);
        for w in pieces.windows(2) {
            assert_eq!(w[0].last(), w[1].first());
        }
    }

    #[test]
    fn decimation_keeps_the_extremes_and_the_ends() {
        let run: Vec<(f64, f64)> = (0..10_000)
            .map(|i| (i as f64, ((i * 7919) % 1000) as f64))
            .collect();
        let d = min_max_decimate(&run, 100);
        assert!(d.len() <= 4 * 100 + 4, "{} points", d.len());
        assert_eq!(d[0], run[0]);
        assert_eq!(d[d.len() - 1], run[run.len() - 1]);
        let max = d.iter().map(|p| p.1).fold(f64::MIN, f64::max);
        let min = d.iter().map(|p| p.1).fold(f64::MAX, f64::min);
        assert_eq!((min, max), (0.0, 999.0));
        assert!(d.windows(2).all(|w| w[0].0 < w[1].0), "order kept");
    }
}
