//! The comparison as one self-contained HTML page: the metrics table, and the images stacked
//! with a slider that wipes between raster and traced, plus buttons that show one image alone
//! (FLIP heatmap and difference included). Images are inline PNG data URIs, so the page can be
//! mailed or attached to a bug as one file. When every image has decoded, a script sets
//! `data-ready="yes"` on the body — what the headless-browser test looks for.

use base64::Engine as _;
use base64::engine::general_purpose::STANDARD;
use candela_engine::image::encode_png;

use super::CompareResult;

fn data_uri(rgb: &[u8], width: u32, height: u32) -> String {
    format!("data:image/png;base64,{}", STANDARD.encode(encode_png(rgb, width, height)))
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

pub fn html(result: &CompareResult, images: [(&str, &Vec<u8>); 4], width: u32, height: u32) -> String {
    let m = &result.metrics;
    let rows = [
        ("RMSE (linear)", format!("{:.5}", m.rmse)),
        ("relMSE (pbrt)", format!("{:.5}", m.rel_mse)),
        ("PSNR (displayed)", if m.psnr.is_finite() { format!("{:.2} dB", m.psnr) } else { "∞".into() }),
        ("SSIM (displayed)", format!("{:.4}", m.ssim)),
        ("mean FLIP", format!("{:.4}", m.flip_mean)),
        ("95th percentile FLIP", format!("{:.4}", m.flip_p95)),
        ("max FLIP", format!("{:.4}", m.flip_max)),
        ("raster frame", format!("{:.1} ms", result.raster_ms)),
        ("traced frame", format!("{:.1} ms", result.traced_ms)),
    ];
    let table: String =
        rows.iter().map(|(k, v)| format!("<tr><th>{}</th><td>{}</td></tr>\n", escape(k), escape(v))).collect();
    let layers: String = images
        .iter()
        .enumerate()
        .map(|(i, (name, rgb))| {
            format!(
                "<img id=\"layer{i}\" class=\"layer\" alt=\"{}\" src=\"{}\">\n",
                escape(name),
                data_uri(rgb, width, height)
            )
        })
        .collect();
    let buttons: String = images
        .iter()
        .enumerate()
        .map(|(i, (name, _))| format!("<button data-show=\"{i}\">{}</button>", escape(name)))
        .collect();
    let title = format!("Candela: raster vs traced — {}", escape(&result.scene));
    format!(
        r#"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>{title}</title>
<style>
body {{ font-family: sans-serif; margin: 2em; background: #f4f4f4; }}
table {{ border-collapse: collapse; margin-bottom: 1.5em; }}
th, td {{ padding: 0.2em 0.8em; border-bottom: 1px solid #ccc; text-align: left; }}
td {{ font-variant-numeric: tabular-nums; }}
#viewer {{ position: relative; width: {width}px; height: {height}px; image-rendering: pixelated; }}
.layer {{ position: absolute; left: 0; top: 0; width: {width}px; height: {height}px; }}
#controls {{ margin: 0.8em 0; }}
</style>
</head>
<body>
<h1>{title}</h1>
<p>{w}×{h}; traced with <code>{integrator}</code> at {spp} spp. Slide to wipe between the raster frame (left) and the traced reference (right).</p>
<table id="metrics">
{table}</table>
<div id="controls">
<input id="wipe" type="range" min="0" max="100" value="50" aria-label="wipe between raster and traced">
<button data-show="wipe">wipe raster | traced</button>{buttons}
</div>
<div id="viewer">
{layers}</div>
<script>
const layers = [...document.querySelectorAll('.layer')];
const wipe = document.getElementById('wipe');
let mode = 'wipe';
function draw() {{
  layers.forEach((img, i) => {{
    if (mode === 'wipe') {{
      img.style.display = i < 2 ? 'block' : 'none';
      img.style.clipPath = i === 0 ? `inset(0 ${{100 - wipe.value}}% 0 0)` : 'none';
      img.style.zIndex = i === 0 ? 2 : 1;
    }} else {{
      img.style.display = String(i) === mode ? 'block' : 'none';
      img.style.clipPath = 'none';
    }}
  }});
}}
wipe.addEventListener('input', () => {{ mode = 'wipe'; draw(); }});
document.querySelectorAll('button[data-show]').forEach(b =>
  b.addEventListener('click', () => {{ mode = b.dataset.show; draw(); }}));
draw();
Promise.all(layers.map(img => img.decode())).then(() => {{ document.body.dataset.ready = 'yes'; }});
</script>
</body>
</html>
"#,
        w = result.width,
        h = result.height,
        integrator = escape(&result.integrator),
        spp = result.spp,
    )
}
