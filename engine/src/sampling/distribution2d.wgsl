// `sampling::Distribution2D`: a piecewise-constant 2D distribution, its tables read through
// `distribution_value(i)` (f32 i of the table buffer, which the including shader declares).
// The record names where its three tables start: the rows' CDF (height + 1 values), the rows'
// conditional CDFs (height × (width + 1)) and the cells' pdfs (width × height).

struct Distribution2D {
    width: u32,
    height: u32,
    marginal: u32,
    conditional: u32,
    pdf: u32,
}

// The largest f32 below 1.
const DISTRIBUTION_ONE_BELOW: f32 = 0.99999994;

// `invert`: the bin of the CDF of `bins` bins starting at `start` that u falls in — the last
// whose start is ≤ u (`partition_point` over the starts, less one) — and where in it.
fn distribution_invert(start: u32, bins: u32, u: f32) -> vec2<f32> {
    var first = 0u;
    var count = bins;
    while count > 0u {
        let step = count / 2u;
        let i = first + step;
        if distribution_value(start + i) <= u {
            first = i + 1u;
            count -= step + 1u;
        } else {
            count = step;
        }
    }
    let bin = max(first, 1u) - 1u;
    let lo = distribution_value(start + bin);
    let hi = distribution_value(start + bin + 1u);
    var t = 0.0;
    if hi > lo {
        t = clamp((u - lo) / (hi - lo), 0.0, DISTRIBUTION_ONE_BELOW);
    }
    return vec2<f32>(f32(bin), t);
}

// `Distribution2D::sample`: the point of [0, 1)² (xy) and its pdf (z).
fn distribution_sample(d: Distribution2D, u: vec2<f32>) -> vec3<f32> {
    let r = distribution_invert(d.marginal, d.height, u.y);
    let row = u32(r.x);
    let c = distribution_invert(d.conditional + row * (d.width + 1u), d.width, u.x);
    let column = u32(c.x);
    let point = vec2<f32>(
        min((c.x + c.y) / f32(d.width), DISTRIBUTION_ONE_BELOW),
        min((r.x + r.y) / f32(d.height), DISTRIBUTION_ONE_BELOW),
    );
    return vec3<f32>(point, distribution_value(d.pdf + row * d.width + column));
}

// `Distribution2D::pdf`.
fn distribution_pdf(d: Distribution2D, p: vec2<f32>) -> f32 {
    let column = min(u32(max(p.x, 0.0) * f32(d.width)), d.width - 1u);
    let row = min(u32(max(p.y, 0.0) * f32(d.height)), d.height - 1u);
    return distribution_value(d.pdf + row * d.width + column);
}
