//! A check of an OBJ file's element lines before `tobj` reads it. `tobj` 4.0 multiplies a face
//! index it has not range-checked (`vt * 2 + 1`), which overflows — a panic with overflow
//! checks, a wrong vertex without them — for indices such as −10¹⁹ that a corrupt file can hold
//! (found by fuzzing, `tests/fuzz/regressions/obj/`). Checking here also lets the error name
//! the line, which `tobj`'s errors do not: vertex lines must hold their numbers, face and line
//! elements must name existing vertices.

use std::path::Path;

use super::MeshLoadError;

/// Positions (`v`), texture coordinates (`vt`) and normals (`vn`), in that order.
const KINDS: [(&str, &str); 3] = [("v", "position"), ("vt", "texture coordinate"), ("vn", "normal")];

/// `v` and `vn` lines need three numbers, `vt` lines one. Every face (`f`) and line (`l`)
/// index must name an existing element: 1…n counting from the file's first, or −1…−k counting
/// back from the line (k elements defined so far). 0 names none.
pub(super) fn check_lines(path: &Path, text: &str) -> Result<(), MeshLoadError> {
    // First pass: every vertex line holds its numbers, and how many of each kind there are
    // (positive face indices may refer forward).
    let mut totals = [0usize; 3];
    for (number, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        let Some(kind) = words.next().and_then(|w| KINDS.iter().position(|(tag, _)| *tag == w)) else { continue };
        totals[kind] += 1;
        let needed = if KINDS[kind].0 == "vt" { 1 } else { 3 };
        if let Some(bad) = words.clone().take(needed).find(|w| w.parse::<f32>().is_err()) {
            return Err(obj_error(path, number, format!("`{bad}` is not a number")));
        }
        if words.count() < needed {
            return Err(obj_error(path, number, format!("`{}` needs {needed} number(s)", line.trim())));
        }
    }
    let mut so_far = [0usize; 3];
    for (number, line) in text.lines().enumerate() {
        match first_word(line) {
            // `tobj` reads line elements (`l`) with the same index parser.
            Some("f" | "l") => {
                for vertex in line.split_whitespace().skip(1) {
                    for (kind, field) in vertex.split('/').enumerate().take(3) {
                        if field.is_empty() {
                            continue; // `v//vn`: no texture coordinate.
                        }
                        let fine = match field.parse::<i64>() {
                            Ok(i) if i > 0 => i as u64 <= totals[kind] as u64,
                            Ok(i) if i < 0 => i.unsigned_abs() <= so_far[kind] as u64,
                            _ => false,
                        };
                        if !fine {
                            let (tag, what) = KINDS[kind];
                            let message = format!(
                                "face vertex `{vertex}` has the {what} index `{field}`, but the file defines {} \
                                 `{tag}` line(s) ({} before this line)",
                                totals[kind], so_far[kind]
                            );
                            return Err(obj_error(path, number, message));
                        }
                    }
                }
            }
            word => {
                if let Some(kind) = KINDS.iter().position(|(tag, _)| word == Some(tag)) {
                    so_far[kind] += 1;
                }
            }
        }
    }
    Ok(())
}

/// An error at 0-based line `number`.
fn obj_error(path: &Path, number: usize, message: String) -> MeshLoadError {
    MeshLoadError::Obj { path: path.to_owned(), message: format!("line {}: {message}", number + 1) }
}

fn first_word(line: &str) -> Option<&str> {
    line.split_whitespace().next()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(text: &str) -> Result<(), String> {
        check_lines(Path::new("m.obj"), text).map_err(|e| e.to_string())
    }

    #[test]
    fn valid_absolute_relative_and_partial_indices_pass() {
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf 1 2 3\nf 1/1 2/1 3/1\nf -3//-1 -2//1 -1//1\n";
        assert_eq!(check(text), Ok(()));
    }

    #[test]
    fn out_of_range_zero_and_huge_indices_name_the_line() {
        let bad = [
            ("v 0 0 0\nf 1 2 3\n", "line 2", "position index `2`"),
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "line 4", "index `0`"),
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/-6 2/1 3/1\n", "line 5", "texture coordinate index `-6`"),
            ("v 0 0 0\nf 1//-9223372036854775808 1 1\n", "line 2", "normal index"),
            ("v 0 0 0\nf 1/x 1 1\n", "line 2", "`x`"),
            ("v 0 0 0\nv 0 0 zero\nf 1 2 3\n", "line 2", "`zero` is not a number"),
            ("v 0 0\nf 1 1 1\n", "line 1", "needs 3 number(s)"),
        ];
        for (text, line, what) in bad {
            let e = check(text).expect_err(text);
            assert!(e.contains("m.obj") && e.contains(line) && e.contains(what), "{e}");
        }
    }
}
