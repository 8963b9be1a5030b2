//! The WebGL2 course's GLSL against the real compilers: every fixture of `webgl_fixtures`, as the
//! term's build delivers it (`glsl::es::build`), linked with artrender's vertex shader of the
//! term, is compiled and linked by Chromium's WebGL2 (headless, ANGLE on SwiftShader: what
//! students run) and by Mesa's OpenGL ES 3.0 (llvmpipe, through EGL). artrender accepts exactly
//! the fixtures Chromium accepts, and so does Mesa but where [`MESA_ACCEPTS`] says why it takes
//! what WebGL2 refuses.

use std::path::Path;
use std::process::Command;

use artrender::glsl::es::build::course_build;
use artrender::glsl::es::compile_kernels;

use crate::glsl_gl::{Api, Gl};
use crate::webgl_fixtures::{Expect, Fixture, FIXTURES};

/// Fixtures Mesa's GLES compiles and WebGL2 refuses, and why. WebGL2 is the rule, as students
/// run it; the test also holds Mesa to these, so the list stays true.
const MESA_ACCEPTS: &[(&str, &str)] = &[
    (
        "texture2D",
        "Mesa takes GLSL ES 1.00's texture2D at #version 300 es; ANGLE, as the specification, does not",
    ),
    (
        "a block comment before #version, kept by Spring 2022's build",
        "GLSL ES allows comments before #version; WebGL2 wants it on the first line",
    ),
];

/// A fixture's two stages as the browser receives them.
fn built(f: &Fixture) -> (String, String) {
    let build = f.term().build;
    (
        course_build(&f.vertex(), build),
        course_build(&f.text(), build),
    )
}

/// `text` as a JavaScript string literal.
fn js_string(text: &str) -> String {
    serde_json::to_string(text).expect("a string")
}

/// Each fixture's verdict in Chromium's WebGL2: `None` where it compiles and links, else the
/// log. One page compiles them all.
fn chromium_verdicts(dir: &Path) -> Vec<Option<String>> {
    let pairs: Vec<String> = FIXTURES
        .iter()
        .map(|f| {
            let (vert, frag) = built(f);
            format!("[{}, {}]", js_string(&vert), js_string(&frag))
        })
        .collect();
    let page = format!(
        r#"<!doctype html><html><body><pre id="out">no result</pre><script>
const pairs = [{}];
// A context of its own for each fixture: in one context, the fixture with a global `const vec3`
// beside a local array made the next fixture's compile fail with an empty log (Chromium 156,
// ANGLE on SwiftShader).
const results = pairs.map(([vs, fs]) => {{
  const gl = document.createElement('canvas').getContext('webgl2');
  if (!gl) return 'no WebGL2';
  const program = gl.createProgram();
  const verdict = (() => {{
    for (const [kind, source] of [[gl.VERTEX_SHADER, vs], [gl.FRAGMENT_SHADER, fs]]) {{
      const s = gl.createShader(kind);
      gl.shaderSource(s, source);
      gl.compileShader(s);
      if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) return 'compile: ' + gl.getShaderInfoLog(s);
      gl.attachShader(program, s);
    }}
    gl.linkProgram(program);
    if (!gl.getProgramParameter(program, gl.LINK_STATUS)) return 'link: ' + gl.getProgramInfoLog(program);
    return null;
  }})();
  const lose = gl.getExtension('WEBGL_lose_context');
  if (lose) lose.loseContext();
  return verdict;
}});
document.getElementById('out').textContent = encodeURIComponent(JSON.stringify(results));
</script></body></html>"#,
        pairs.join(",\n")
    );
    let file = dir.join("fixtures.html");
    std::fs::write(&file, page).expect("the page written");
    let chromium = std::env::var("CHROMIUM").unwrap_or_else(|_| "chromium".into());
    let out = Command::new(&chromium)
        .args([
            "--headless=new",
            "--use-angle=swiftshader",
            "--enable-unsafe-swiftshader",
            "--no-sandbox",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            &format!("--user-data-dir={}", dir.join("profile").display()),
            "--dump-dom",
            &format!("file://{}", file.display()),
        ])
        .output()
        .unwrap_or_else(|e| panic!("cannot start {chromium} (apt-get install chromium): {e}"));
    let dom = String::from_utf8_lossy(&out.stdout);
    let encoded = dom
        .split("<pre id=\"out\">")
        .nth(1)
        .and_then(|rest| rest.split("</pre>").next())
        .unwrap_or_else(|| panic!("no result in Chromium's page: {dom}"));
    let json = percent_decode(encoded);
    serde_json::from_str(&json).unwrap_or_else(|e| panic!("Chromium's results {json:?}: {e}"))
}

/// `%XX` escapes decoded (what `encodeURIComponent` writes).
fn percent_decode(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut k = 0;
    while k < b.len() {
        if b[k] == b'%' && k + 2 < b.len() {
            if let Ok(v) = u8::from_str_radix(&text[k + 1..k + 3], 16) {
                out.push(v);
                k += 3;
                continue;
            }
        }
        out.push(b[k]);
        k += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

#[test]
fn chromium_mesa_and_artrender_accept_the_same_fixtures() {
    let dir = std::env::temp_dir().join(format!("artrender-webgl-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    let chromium = chromium_verdicts(&dir);
    assert_eq!(chromium.len(), FIXTURES.len());
    assert!(
        chromium.iter().all(|v| v.as_deref() != Some("no WebGL2")),
        "Chromium has no WebGL2 here"
    );
    let gles = Gl::with(Api::Es30);
    let mut disagreements = Vec::new();
    for (f, browser) in FIXTURES.iter().zip(&chromium) {
        let (vert, frag) = built(f);
        let mesa = gles.program(f.name, &vert, &frag).err();
        let ours = compile_kernels(f.term(), f.file, f.file, &f.text(), 256).err();
        let refused = matches!(f.expect, Expect::Refused(_));
        let line = format!(
            "{}: expected {}; Chromium {}; Mesa {}; artrender {}",
            f.name,
            if refused { "refused" } else { "accepted" },
            browser.as_deref().unwrap_or("accepts"),
            mesa.as_deref().unwrap_or("accepts"),
            ours.as_ref()
                .map_or("accepts".to_string(), |e| e.to_string()),
        );
        let mesa_refuses = refused && !MESA_ACCEPTS.iter().any(|(n, _)| *n == f.name);
        if browser.is_some() != refused
            || ours.is_some() != refused
            || mesa.is_some() != mesa_refuses
        {
            disagreements.push(line);
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    assert!(
        disagreements.is_empty(),
        "{} of {} fixtures:\n{}",
        disagreements.len(),
        FIXTURES.len(),
        disagreements.join("\n")
    );
}
