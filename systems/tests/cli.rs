//! The `candela` binary as a user runs it.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn candela(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_candela")).args(args).current_dir(repo()).output().expect("candela runs")
}

/// Starts `candela` with `args`, sends `signal` once it has reported progress (its first
/// `candela: N of M …` line: samples or frames are done, however slow the machine), and
/// returns what it printed. (No sleep: a slow machine only makes the wait longer.)
fn interrupted(args: &[&str], signal: &str) -> Output {
    use std::io::BufRead;
    let mut child = Command::new(env!("CARGO_BIN_EXE_candela"))
        .args(args)
        .current_dir(repo())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut stderr = std::io::BufReader::new(child.stderr.take().unwrap());
    let mut printed = String::new();
    loop {
        let mut line = String::new();
        if stderr.read_line(&mut line).unwrap() == 0 {
            panic!("candela ended before reporting progress: {printed}");
        }
        printed += &line;
        if line.starts_with("candela: ") && line.contains(" of ") {
            break;
        }
    }
    assert!(Command::new("kill").args([signal, &child.id().to_string()]).status().unwrap().success());
    let mut rest = String::new();
    std::io::Read::read_to_string(&mut stderr, &mut rest).unwrap();
    let status = child.wait().unwrap();
    Output { status, stdout: Vec::new(), stderr: (printed + &rest).into_bytes() }
}

/// A traced render of 100,000 spp stopped by a signal: the command failed (exit 1) saying it was
/// interrupted, and `exr` holds whole sample passes — its sidecar's count between 1 and the
/// total, every pixel finite, most of them lit. Returns the count.
fn kept_the_samples_taken(out: &Output, exr: &Path) -> u64 {
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("interrupted"), "{stderr}");
    let mut sidecar = exr.as_os_str().to_owned();
    sidecar.push(".json");
    let sidecar: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(sidecar).unwrap()).unwrap();
    let spp = sidecar["spp"].as_u64().unwrap();
    assert!(spp > 0 && spp < 100_000, "{spp} samples were kept");
    let image = image::open(exr).unwrap().into_rgb32f();
    assert!(image.as_raw().iter().all(|v| v.is_finite()), "every pixel finite");
    let lit = image.pixels().filter(|p| p.0.iter().any(|&v| v > 0.0)).count();
    assert!(lit > image.pixels().len() / 2, "most pixels hold samples: {lit}");
    spp
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_owned()
}

fn out_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("candela-cli-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

#[test]
fn info_prints_entities_and_the_same_plan_the_engine_reports() {
    let out = candela(&["info", "scenes/cornell_box.ron"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(stdout.contains("cameras             1"), "{stdout}");
    assert!(stdout.contains("meshes              8 (36 triangles)"), "{stdout}");
    assert!(stdout.contains("casting shadows     1 light(s)"), "{stdout}");
    let engine = candela_systems::engine_for_scene_file(&repo().join("scenes/cornell_box.ron")).unwrap();
    let plan = engine.plan().to_string();
    assert!(stdout.ends_with(&plan), "info's plan:\n{stdout}\nengine's plan:\n{plan}");
    assert!(plan.contains("simulate   skipped: nothing is animated"));
    assert!(plan.contains("shadow     runs"), "the area light casts shadows");
    assert!(stdout.contains("numerical warnings:\n  none\n"), "{stdout}");
    assert!(stdout.contains("environment         none"), "{stdout}");
    // A map's environment: its size and mean radiance.
    let out = candela(&["info", "scenes/env_spheres.ron"]);
    assert!(text(&out.stdout).contains("environment         map 256×128, mean radiance ["), "{}", text(&out.stdout));
}

/// On a headless machine (no `XDG_RUNTIME_DIR`) listing the GPU adapters prints no driver
/// message: Mesa's device-select layer would make libwayland print a false "error:" twice.
#[test]
fn info_on_a_headless_machine_prints_no_false_error() {
    let out = Command::new(env!("CARGO_BIN_EXE_candela"))
        .args(["info", "scenes/cornell_box.ron"])
        .current_dir(repo())
        .env_remove("XDG_RUNTIME_DIR")
        .env_remove("NODEVICE_SELECT")
        .output()
        .expect("candela runs");
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stderr = text(&out.stderr);
    assert!(!stderr.contains("error"), "stderr: {stderr}");
    assert!(text(&out.stdout).contains("GPU adapters:"), "the adapters were listed");
}

/// `info` lists numerical warnings with counts before any frame runs, and `render` prints the
/// frame report's: the same kinds and numbers.
#[test]
fn info_and_render_list_numerical_warnings_with_counts() {
    let out = candela(&["info", "scenes/hard/degenerate_geometry.ron"]);
    let stdout = text(&out.stdout);
    assert!(stdout.contains("  6 triangles with zero area (never drawn)\n"), "{stdout}");
    assert!(stdout.contains("  198 vertex normals zero or not finite (replaced by smooth normals)\n"), "{stdout}");
    let dir = std::env::temp_dir().join(format!("candela-cli-warnings-{}", std::process::id()));
    let png = dir.join("flat.png");
    let out = candela(&["render", "scenes/hard/mirrored_and_flattened.ron", "--out", png.to_str().unwrap()]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("warning: 2 entities flattened by a zero scale (never drawn) (propagate pass)"),
        "{stderr}"
    );
    let info = text(&candela(&["info", "scenes/hard/mirrored_and_flattened.ron"]).stdout);
    assert!(info.contains("  2 entities flattened by a zero scale (never drawn)\n"), "{info}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Renders `scene` with `extra` options into a PNG in a fresh folder with a `--report`, which
/// must succeed; returns the PNG's path and the passes of the report's first frame.
fn render_with_report(tag: &str, scene: &str, extra: &[&str]) -> (PathBuf, Vec<serde_json::Value>) {
    let dir = out_dir(tag);
    let (png, report) = (dir.join("frame.png"), dir.join("report.json"));
    let mut args = vec!["render", scene, "--out", png.to_str().unwrap(), "--report", report.to_str().unwrap()];
    args.extend_from_slice(extra);
    let out = candela(&args);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    (png, json["frames"][0]["passes"].as_array().unwrap().clone())
}

#[test]
fn render_writes_the_png_and_a_report() {
    let (png, passes) = render_with_report("render", "scenes/cornell_box.ron", &[]);
    let image = image::open(&png).unwrap();
    assert_eq!((image.width(), image.height()), (256, 256));
    let shadow = passes.iter().find(|p| p["name"] == "shadow").unwrap();
    assert_eq!(shadow["ran"], true);
    assert_eq!(shadow["counts"]["lights"], 1, "the area light's cube map");
    let cull = passes.iter().find(|p| p["name"] == "cull").unwrap();
    assert_eq!(cull["counts"]["visible"], 8);
    assert_eq!(passes.iter().find(|p| p["name"] == "output").unwrap()["counts"]["images_written"], 1);
}

#[test]
fn multi_frame_exr_output_follows_the_pattern_with_overrides() {
    let dir = out_dir("frames");
    let pattern = dir.join("spin_{:03}.exr");
    let out = candela(&[
        "render",
        "scenes/spinning_hierarchy.ron",
        "--frames",
        "3",
        "--width",
        "64",
        "--height",
        "48",
        "--msaa",
        "2",
        "--threads",
        "1",
        "--out",
        pattern.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let frames: Vec<_> =
        (0..3).map(|i| image::open(dir.join(format!("spin_{i:03}.exr"))).unwrap().into_rgb32f()).collect();
    assert_eq!(frames[0].dimensions(), (64, 48));
    assert_ne!(frames[0].as_raw(), frames[2].as_raw(), "the scene spins");
    assert!(frames[2].as_raw().iter().all(|v| v.is_finite()));
}

#[test]
fn mistakes_are_reported_without_a_panic() {
    let bad = candela(&["render", "tests/scenes/bad/unknown_field.ron"]);
    assert_eq!(bad.status.code(), Some(1));
    let stderr = text(&bad.stderr);
    assert!(stderr.contains("unknown_field.ron:3:26:") && !stderr.contains("panicked"), "{stderr}");

    let overwrite = candela(&["render", "scenes/cornell_box.ron", "--frames", "2", "--out", "/tmp/x.png"]);
    assert_eq!(overwrite.status.code(), Some(1));
    assert!(text(&overwrite.stderr).contains("use a pattern such as"), "{}", text(&overwrite.stderr));

    let unwritable = candela(&["render", "scenes/cornell_box.ron", "--out", "/proc/candela/x.png"]);
    assert_eq!(unwritable.status.code(), Some(1));
    assert!(text(&unwritable.stderr).contains("/proc/candela/x.png"), "{}", text(&unwritable.stderr));

    let msaa = candela(&["render", "scenes/cornell_box.ron", "--msaa", "3"]);
    assert!(!msaa.status.success());
    assert!(text(&msaa.stderr).contains("possible values: 1, 2, 4, 8, 16"), "{}", text(&msaa.stderr));
}

#[test]
fn bench_raster_prints_the_documented_json() {
    let out = candela(&["bench", "raster", "scenes/meshes/bunny.ply", "--res", "128", "--frames", "2", "--json"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let json: serde_json::Value = serde_json::from_str(text(&out.stdout).trim()).unwrap();
    for key in [
        "mesh",
        "triangles",
        "res",
        "msaa",
        "threads",
        "frame_ms_min",
        "frame_ms_median",
        "frame_ms_max",
        "mtris_per_s",
    ] {
        assert!(json.get(key).is_some(), "missing {key}: {json}");
    }
    assert_eq!(json["triangles"], 3674);
    assert_eq!(json["res"], 128);
}

/// A scene instead of a mesh: its first camera, `--res` wide with its aspect (320×240 → 64×48),
/// with and without its textures.
#[test]
fn bench_raster_draws_a_scene_with_and_without_its_textures() {
    for untextured in [false, true] {
        let mut args = vec!["bench", "raster", "scenes/textured.ron", "--res", "64", "--frames", "1", "--json"];
        if untextured {
            args.push("--untextured");
        }
        let out = candela(&args);
        assert!(out.status.success(), "{}", text(&out.stderr));
        let json: serde_json::Value = serde_json::from_str(text(&out.stdout).trim()).unwrap();
        assert_eq!((json["res"].as_u64(), json["height"].as_u64()), (Some(64), Some(48)), "{json}");
        // The plane (2 triangles) and the 64×32-facet sphere (3968).
        assert_eq!(json["triangles"], 3970);
    }
}

#[test]
fn bench_trace_prints_the_documented_json_with_its_runs() {
    let out = candela(&["bench", "trace", "scenes/cornell_box.ron", "--spp", "1", "--runs", "2", "--json"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let json: serde_json::Value = serde_json::from_str(text(&out.stdout).trim()).unwrap();
    for key in ["scene", "width", "height", "spp", "threads", "runs", "prepare_ms", "trace_ms", "samples_per_s"] {
        assert!(json.get(key).is_some(), "missing {key}: {json}");
    }
    assert_eq!((json["spp"].as_u64(), json["runs"].as_u64()), (Some(1), Some(2)));
    let (ms, rate) = (json["trace_ms"].as_f64().unwrap(), json["samples_per_s"].as_f64().unwrap());
    assert!(ms > 0.0 && rate.is_finite(), "{json}");
    // The rate counts one frame's samples (width × height × spp) over the reported time.
    assert!((rate * ms * 1e-3 - 256.0 * 256.0).abs() < 1.0, "{json}");
}

#[test]
fn ctrl_c_stops_a_traced_render_and_keeps_the_samples_taken() {
    let dir = out_dir("sigint");
    let exr = dir.join("cornell.exr");
    let args =
        ["render", "scenes/cornell_box.ron", "--mode", "trace", "--spp", "100000", "--out", exr.to_str().unwrap()];
    kept_the_samples_taken(&interrupted(&args, "-INT"), &exr);
}

#[test]
fn both_mode_writes_raster_traced_and_variance_images() {
    let dir = out_dir("both");
    let png = dir.join("furnace.png");
    let out = candela(&[
        "render",
        "scenes/furnace.ron",
        "--mode",
        "both",
        "--spp",
        "4",
        "--width",
        "32",
        "--height",
        "32",
        "--variance",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    for f in ["furnace.png", "furnace.traced.png", "furnace.traced.png.json", "furnace.variance.exr"] {
        assert!(dir.join(f).exists(), "{f} missing");
    }
    assert!(text(&out.stderr).contains("traced 4 spp"), "{}", text(&out.stderr));
}

/// A headless Chromium on PATH, if any.
fn browser() -> Option<&'static str> {
    ["chromium-headless-shell", "chromium", "chromium-browser", "google-chrome"]
        .into_iter()
        .find(|b| Command::new(b).arg("--version").output().is_ok_and(|o| o.status.success()))
}

#[test]
fn compare_writes_images_metrics_and_a_page_that_loads_in_a_browser() {
    let dir = out_dir("compare");
    let out = candela(&["compare", "scenes/cornell_box.ron", "--spp", "4", "--out", dir.to_str().unwrap()]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(text(&out.stdout).contains("mean FLIP"), "{}", text(&out.stdout));
    for file in
        ["raster.exr", "raster.png", "traced.exr", "traced.png", "flip.png", "diff.png", "metrics.json", "report.html"]
    {
        assert!(dir.join(file).is_file(), "{file} written");
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("metrics.json")).unwrap()).unwrap();
    for key in ["rmse", "rel_mse", "psnr", "ssim", "flip_mean", "flip_p95", "flip_max"] {
        let v = json["metrics"][key].as_f64().unwrap_or_else(|| panic!("metrics.{key}: {json}"));
        assert!(v.is_finite() && v >= 0.0, "{key} = {v}");
    }
    assert!(json["raster_ms"].as_f64().unwrap() > 0.0 && json["traced_ms"].as_f64().unwrap() > 0.0);
    let flip = image::open(dir.join("flip.png")).unwrap();
    assert_eq!((flip.width(), flip.height()), (256, 256));

    let Some(browser) = browser() else {
        assert!(
            std::env::var("CANDELA_REQUIRE_BROWSER").as_deref() != Ok("1"),
            "CANDELA_REQUIRE_BROWSER=1 but no headless Chromium is installed"
        );
        eprintln!(
            "skipped: no headless Chromium on PATH to load report.html (apt-get install chromium-headless-shell)"
        );
        return;
    };
    let page = format!("file://{}", dir.join("report.html").canonicalize().unwrap().display());
    let dom = Command::new(browser)
        .args(["--headless", "--no-sandbox", "--disable-gpu", "--virtual-time-budget=10000", "--dump-dom", &page])
        .output()
        .expect("browser runs");
    let dom = text(&dom.stdout);
    assert!(
        dom.contains(r#"data-ready="yes""#),
        "every image decoded and the script ran: {}",
        &dom[..dom.len().min(400)]
    );
    assert!(dom.contains("mean FLIP") && dom.contains("id=\"wipe\""), "the table and the slider are there");
}

/// The ★ rows of sweep.md as (ms, FLIP), in the table's (time) order.
fn front_rows(md: &str) -> Vec<(f64, f64)> {
    md.lines()
        .filter(|l| l.starts_with('|') && l.trim_end().ends_with("★ |"))
        .map(|l| {
            let cells: Vec<&str> = l.split('|').map(str::trim).filter(|c| !c.is_empty()).collect();
            let n = cells.len();
            (cells[n - 5].parse().unwrap(), cells[n - 4].parse().unwrap())
        })
        .collect()
}

#[test]
fn a_two_by_two_sweep_writes_the_table_both_plots_and_a_monotone_front() {
    for (knobs, tag) in [(["spp=2,8", "integrator=path,direct"], "trace"), (["msaa=1,4", "aa=none,fxaa"], "raster")] {
        let dir = out_dir(&format!("sweep-{tag}"));
        let out = candela(&[
            "sweep",
            "scenes/cornell_box.ron",
            "--knob",
            knobs[0],
            "--knob",
            knobs[1],
            "--reference-spp",
            "32",
            "--width",
            "48",
            "--height",
            "48",
            "--runs",
            "1",
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert!(out.status.success(), "{tag}: {}", text(&out.stderr));
        let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
        let lines: Vec<&str> = csv.lines().collect();
        let (k0, k1) = (knobs[0].split('=').next().unwrap(), knobs[1].split('=').next().unwrap());
        assert_eq!(lines[0], format!("{k0},{k1},ms,rmse,relmse,flip"), "{tag}");
        assert_eq!(lines.len(), 5, "{tag}: 4 settings + header:\n{csv}");
        for row in &lines[1..] {
            let numbers: Vec<f64> = row.split(',').skip(2).map(|v| v.parse().unwrap()).collect();
            assert!(numbers.iter().all(|v| v.is_finite() && *v >= 0.0) && numbers[0] > 0.0, "{tag}: {row}");
        }
        let png = image::open(dir.join("sweep.png")).unwrap();
        assert_eq!((png.width(), png.height()), (960, 640));
        let svg = std::fs::read_to_string(dir.join("sweep.svg")).unwrap();
        assert!(svg.contains("<svg") && svg.contains("Pareto front"), "{tag}: the SVG has its legend");
        let md = std::fs::read_to_string(dir.join("sweep.md")).unwrap();
        assert!(md.contains("the cheapest setting is") || md.contains("no setting reaches"), "{md}");
        let front = front_rows(&md);
        assert!(!front.is_empty(), "{tag}: {md}");
        for w in front.windows(2) {
            assert!(w[1].0 >= w[0].0 && w[1].1 < w[0].1, "{tag}: more time bought more error on the front: {front:?}");
        }
    }
}

#[test]
fn sweep_refuses_unknown_knobs_and_mixed_renderers_with_the_valid_choices() {
    let dir = out_dir("sweep-bad");
    let out = candela(&["sweep", "scenes/cornell_box.ron", "--knob", "colour=red", "--out", dir.to_str().unwrap()]);
    assert!(!out.status.success());
    let err = text(&out.stderr);
    assert!(err.contains("unknown knob 'colour'") && err.contains("shadow_filter"), "{err}");
    let out = candela(&[
        "sweep",
        "scenes/cornell_box.ron",
        "--knob",
        "spp=1,2",
        "--knob",
        "msaa=1,4",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    assert!(text(&out.stderr).contains("one renderer at a time"), "{}", text(&out.stderr));
    let out = candela(&["sweep", "scenes/cornell_box.ron", "--knob", "aa=smaa", "--out", dir.to_str().unwrap()]);
    assert!(text(&out.stderr).contains("valid values: none, fxaa, taa"), "{}", text(&out.stderr));
}

/// SIGTERM is a stop request as SIGINT is: a traced render keeps the samples it has, and a
/// multi-frame raster render finishes the frame in flight, writes it, and says how many it wrote.
#[test]
fn sigterm_stops_renders_and_keeps_what_was_done() {
    let dir = out_dir("sigterm");
    let exr = dir.join("traced.exr");
    let args =
        ["render", "scenes/cornell_box.ron", "--mode", "trace", "--spp", "100000", "--out", exr.to_str().unwrap()];
    kept_the_samples_taken(&interrupted(&args, "-TERM"), &exr);

    let pattern = dir.join("frame_{:06}.png");
    let args = [
        "render",
        "scenes/spinning_hierarchy.ron",
        "--frames",
        "100000",
        "--width",
        "32",
        "--height",
        "24",
        "--out",
        pattern.to_str().unwrap(),
    ];
    let out = interrupted(&args, "-TERM");
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    let written = std::fs::read_dir(&dir)
        .unwrap()
        .filter(|e| e.as_ref().unwrap().file_name().to_string_lossy().starts_with("frame_"))
        .count();
    assert!(written > 0, "{stderr}");
    assert!(
        stderr.contains(&format!("interrupted: {written} of 100000 frame(s) written")),
        "{written} files; {stderr}"
    );
}

/// An output that cannot become a file (a path under a regular file) is refused before
/// rendering; a missing folder is created. A write that fails afterwards (a full disk:
/// `/dev/full`, since CI runs as root and permissions would not stop it) keeps the image in a
/// rescue file that the message names, and the exit status says it failed.
#[test]
fn unwritable_outputs_are_refused_early_or_rescued() {
    let dir = out_dir("unwritable");
    let file = dir.join("a_file");
    std::fs::write(&file, "x").unwrap();
    let under_file = file.join("deeper/x.png");
    let started = std::time::Instant::now();
    let args = [
        "render",
        "scenes/cornell_box.ron",
        "--mode",
        "trace",
        "--spp",
        "100000",
        "--out",
        under_file.to_str().unwrap(),
    ];
    let result = candela(&args);
    let stderr = text(&result.stderr);
    assert_eq!(result.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("is not a folder") && stderr.contains(&under_file.display().to_string()), "{stderr}");
    assert!(started.elapsed().as_secs() < 10, "refused before the 100000-spp render");
    let missing = dir.join("new/folder/x.png");
    let result = candela(&[
        "render",
        "scenes/cornell_box.ron",
        "--width",
        "8",
        "--height",
        "8",
        "--out",
        missing.to_str().unwrap(),
    ]);
    assert!(result.status.success() && missing.is_file(), "{}", text(&result.stderr));

    let full = dir.join("full.png");
    let _ = std::fs::remove_file(&full);
    std::os::unix::fs::symlink("/dev/full", &full).unwrap();
    let result = candela(&[
        "render",
        "scenes/cornell_box.ron",
        "--width",
        "32",
        "--height",
        "32",
        "--out",
        full.to_str().unwrap(),
    ]);
    let stderr = text(&result.stderr);
    assert_eq!(result.status.code(), Some(1), "{stderr}");
    let rescued = stderr
        .split("the image was saved to ")
        .nth(1)
        .and_then(|s| s.split(" instead").next())
        .unwrap_or_else(|| panic!("{stderr}"));
    let image = image::open(rescued).unwrap();
    assert_eq!((image.width(), image.height()), (32, 32));
}

/// `--memory-limit` (GiB) refuses a render whose estimate passes it, before anything is
/// written, with a non-zero exit code.
#[test]
fn render_refuses_a_render_over_the_memory_limit() {
    let dir = std::env::temp_dir().join(format!("candela-cli-memory-{}", std::process::id()));
    let png = dir.join("box.png");
    let out =
        candela(&["render", "scenes/cornell_box.ron", "--memory-limit", "0.0001", "--out", png.to_str().unwrap()]);
    assert!(!out.status.success());
    let stderr = text(&out.stderr);
    assert!(stderr.contains("this render needs about") && stderr.contains("lower"), "{stderr}");
    assert!(!png.exists());
}

/// Whether a wgpu adapter exists for the `--backend wgpu` tests; without one they print why and
/// pass, unless `CANDELA_REQUIRE_GPU` asks for one (CI).
fn gpu_present(test: &str) -> bool {
    let present = !candela_engine::backend::gpu::adapters().is_empty();
    let required = std::env::var("CANDELA_REQUIRE_GPU").is_ok_and(|v| !v.is_empty() && v != "0");
    assert!(present || !required, "{test}: CANDELA_REQUIRE_GPU is set but wgpu found no adapter");
    if !present {
        println!("{test}: skipped, wgpu found no adapter");
    }
    present
}

/// `--backend wgpu` from the command line: the raster frame's passes run on wgpu (the report
/// says so), a traced render stopped by SIGTERM mid-trace keeps a film of whole sample passes
/// (the sidecar's count, every pixel finite and lit), and a pass wgpu cannot run (Whitted)
/// fails the command with a non-zero exit that names it.
#[test]
fn the_wgpu_backend_from_the_command_line_runs_stops_and_fails_cleanly() {
    if !gpu_present("wgpu cli") {
        return;
    }
    let (_, passes) = render_with_report("wgpu", "scenes/shadows_spot.ron", &["--backend", "wgpu"]);
    for name in ["shadow", "raster"] {
        let pass = passes.iter().find(|p| p["name"] == name).unwrap_or_else(|| panic!("{name} in {passes:?}"));
        assert_eq!(pass["backend"], "wgpu", "{name}: {pass}");
    }

    let dir = out_dir("wgpu");
    let exr = dir.join("traced.exr");
    let args = [
        "render",
        "scenes/cornell_box.ron",
        "--backend",
        "wgpu",
        "--mode",
        "trace",
        "--width",
        "64",
        "--height",
        "64",
        "--spp",
        "100000",
        "--out",
        exr.to_str().unwrap(),
    ];
    kept_the_samples_taken(&interrupted(&args, "-TERM"), &exr);

    let out = candela(&[
        "render",
        "scenes/cornell_box.ron",
        "--backend",
        "wgpu",
        "--mode",
        "trace",
        "--integrator",
        "whitted",
        "--spp",
        "1",
        "--out",
        dir.join("w.exr").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1), "a failed pass fails the command");
    let stderr = text(&out.stderr);
    assert!(stderr.contains("Whitted") && stderr.contains("--backend cpu"), "{stderr}");
    assert!(!dir.join("w.exr").exists(), "no image of a frame the backend could not finish");
}
