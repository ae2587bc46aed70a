//! What an import read and what it left out: counts of each kind of element, and a line for
//! each thing skipped with why (`candela info FILE.glb` prints both; a render says the skipped
//! lines on stderr).

use std::fmt;
use std::path::PathBuf;

#[derive(Clone, Debug, Default, PartialEq)]
pub struct GltfReport {
    pub path: PathBuf,
    pub nodes: usize,
    pub meshes: usize,
    /// Triangle primitives imported (each one mesh asset).
    pub primitives: usize,
    pub materials: usize,
    /// Decoded images (an image read both as colour and as data counts twice).
    pub textures: usize,
    pub cameras: usize,
    pub lights: usize,
    pub animations: usize,
    /// What was not imported, and why, one line each.
    pub skipped: Vec<String>,
}

impl GltfReport {
    pub(crate) fn skip(&mut self, line: impl Into<String>) {
        let line = line.into();
        if !self.skipped.contains(&line) {
            self.skipped.push(line);
        }
    }
}

impl fmt::Display for GltfReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "{}", self.path.display())?;
        let counts = [
            ("nodes", self.nodes),
            ("meshes", self.meshes),
            ("primitives", self.primitives),
            ("materials", self.materials),
            ("textures", self.textures),
            ("cameras", self.cameras),
            ("lights", self.lights),
            ("animations", self.animations),
        ];
        for (what, n) in counts {
            writeln!(f, "  {what:<11} {n}")?;
        }
        if self.skipped.is_empty() {
            writeln!(f, "  skipped     nothing")
        } else {
            writeln!(f, "  skipped:")?;
            self.skipped.iter().try_for_each(|s| writeln!(f, "    {s}"))
        }
    }
}
