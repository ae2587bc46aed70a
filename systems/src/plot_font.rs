//! The plots' font: DejaVu Sans, embedded (assets/fonts), so plotting needs no system fonts.
//! The sweep's plots and the docs' figures (`tests/examples`) register it once per process.

use std::sync::Once;

use plotters::style::FontStyle;

static FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");

/// Makes "sans-serif" the embedded DejaVu Sans for every later plotters text.
pub fn register_plot_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TrueType font, embedded at build time.
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
            .unwrap_or_else(|_| panic!("the embedded DejaVu Sans font parses"));
    });
}
