//! `ctask lsp` with a real third-party client: Neovim's built-in LSP client, headless,
//! set up by `editors/neovim/ctask.lua`, opening a copy of an example with an injected
//! error, writing the diagnostics it received to a file, then applying the quick fix the
//! server offers and waiting for the diagnostics to clear, then finding the references of an
//! action and renaming it with the client's own commands (Neovim 0.7 or later). Skips
//! with the reason printed where `nvim` is not installed, and fails then under
//! `CTASK_REQUIRE_SHARED=1`; `.ci/run` installs it and sets that variable.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// How long Neovim may take before the test gives up on it. It only keeps a broken setup
/// from hanging the test run; it is not a performance threshold.
const PATIENCE: Duration = Duration::from_secs(120);

const SCRIPT: &str = r#"
local root = os.getenv('CTASK_REPO')
package.path = root .. '/editors/neovim/?.lua;' .. package.path
require('ctask').setup({ cmd = { os.getenv('CTASK_BIN'), 'lsp' } })
vim.cmd('edit ' .. vim.fn.fnameescape(os.getenv('CTASK_FILE')))
local buf = vim.api.nvim_get_current_buf()
local function code(d)
  if d.code then return d.code end
  local lsp = d.user_data and d.user_data.lsp
  return lsp and lsp.code or '?'
end
local got = vim.wait(100000, function() return #vim.diagnostic.get(buf) > 0 end, 50)
local lines = { 'filetype\t' .. vim.bo[buf].filetype, 'waited\t' .. tostring(got) }
for _, d in ipairs(vim.diagnostic.get(buf)) do
  local msg = d.message:gsub('\n', ' ')
  table.insert(lines, string.format('%s\t%d\t%d\t%s', code(d), d.lnum, d.col, msg))
end
-- The quick fix of the unknown name, asked for and applied as Neovim 0.7 can (its
-- `code_action` has no way to apply without asking).
for _, d in ipairs(vim.diagnostic.get(buf)) do
  if code(d) == 'C0101' then
    vim.api.nvim_win_set_cursor(0, { d.lnum + 1, d.col })
    local params = vim.lsp.util.make_range_params()
    params.context = { diagnostics = {} }
    local res = vim.lsp.buf_request_sync(buf, 'textDocument/codeAction', params, 100000)
    for id, r in pairs(res or {}) do
      local action = (r.result or {})[1]
      if action and action.kind == 'quickfix' and action.edit then
        vim.lsp.util.apply_workspace_edit(action.edit, vim.lsp.get_client_by_id(id).offset_encoding)
        table.insert(lines, 'fixed\t' .. action.title)
        table.insert(lines, 'line\t' .. vim.api.nvim_buf_get_lines(buf, d.lnum, d.lnum + 1, false)[1])
      end
    end
  end
end
local clean = vim.wait(100000, function() return #vim.diagnostic.get(buf) == 0 end, 50)
table.insert(lines, 'clean\t' .. tostring(clean))
-- References and rename of the action `grasp`, from its call in `pick_place`.
local row = 0
for i, l in ipairs(vim.api.nvim_buf_get_lines(buf, 0, -1, false)) do
  if l == '  grasp(o)' then row = i end
end
vim.api.nvim_win_set_cursor(0, { row, 3 })
vim.lsp.buf.references({ includeDeclaration = true })
local refs = vim.wait(100000, function() return #vim.fn.getqflist() > 0 end, 50)
table.insert(lines, 'references\t' .. tostring(refs) .. '\t' .. #vim.fn.getqflist())
-- The references open the quickfix window; the rename is asked from the buffer again.
vim.cmd('cclose')
vim.api.nvim_set_current_buf(buf)
vim.api.nvim_win_set_cursor(0, { row, 3 })
vim.lsp.buf.rename('take')
local function has(line)
  for _, l in ipairs(vim.api.nvim_buf_get_lines(buf, 0, -1, false)) do
    if l == line then return true end
  end
  return false
end
local renamed = vim.wait(100000, function() return has('  take(o)') end, 50)
local def = false
for _, l in ipairs(vim.api.nvim_buf_get_lines(buf, 0, -1, false)) do
  if l:find('^action take%(o: object%) = sequence {$') then def = true end
end
table.insert(lines, 'rename\t' .. tostring(renamed) .. '\t' .. tostring(def))
vim.fn.writefile(lines, os.getenv('CTASK_OUT'))
for _, c in pairs(vim.lsp.get_active_clients()) do c.stop() end
vim.wait(5000, function() return #vim.lsp.get_active_clients() == 0 end, 50)
vim.cmd('qa!')
"#;

#[test]
fn neovim_shows_diagnostics_finds_references_and_renames() {
    let test = "neovim_shows_diagnostics_finds_references_and_renames";
    let Some(nvim) = ctask_testenv::program_or_skip(test, "nvim", "apt-get install neovim") else {
        return;
    };
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let repo = std::fs::canonicalize(repo).unwrap();
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("ctask-nvim-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(repo.join("examples/pick_place.ctask")).unwrap();
    let broken = text.replace("  drive_near(s)", "  drive_nearr(s)");
    assert_ne!(
        broken, text,
        "the example still has the line the test breaks"
    );
    let file = dir.join("pick_place.ctask");
    std::fs::write(&file, &broken).unwrap();
    let script = dir.join("test.lua");
    std::fs::write(&script, SCRIPT).unwrap();
    let out = dir.join("diagnostics.tsv");

    let mut child = Command::new(&nvim)
        .args(["--headless", "--clean", "-i", "NONE", "-n", "-c"])
        .arg(format!("luafile {}", script.display()))
        .env("CTASK_REPO", &repo)
        .env("CTASK_BIN", env!("CARGO_BIN_EXE_ctask"))
        .env("CTASK_FILE", &file)
        .env("CTASK_OUT", &out)
        // Neovim's logs and state go to the scratch directory, not the user's home.
        .env("XDG_STATE_HOME", dir.join("state"))
        .env("XDG_CACHE_HOME", dir.join("cache"))
        .env("XDG_DATA_HOME", dir.join("data"))
        .env("XDG_CONFIG_HOME", dir.join("config"))
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("nvim starts");
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > PATIENCE {
            let _ = child.kill();
            panic!("nvim did not finish");
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    let report = std::fs::read_to_string(&out).unwrap_or_else(|e| {
        let mut err = String::new();
        if let Some(mut s) = child.stderr.take() {
            use std::io::Read;
            let _ = s.read_to_string(&mut err);
        }
        panic!("no report from nvim ({status}): {e}\n{err}")
    });
    let lines: Vec<&str> = report.lines().collect();
    assert_eq!(lines[0], "filetype\tctask", "{report}");
    assert_eq!(lines[1], "waited\ttrue", "{report}");
    // Neovim counts lines from 0, like LSP.
    let line = broken[..broken.find("drive_nearr").unwrap()]
        .matches('\n')
        .count();
    let want = format!("C0101\t{line}\t2\tunknown action `drive_nearr`");
    assert!(lines[2..].iter().any(|l| l.starts_with(&want)), "{report}");
    for want in [
        "fixed\tReplace with `drive_near`",
        "line\t  drive_near(s)",
        "clean\ttrue",
    ] {
        assert!(lines.contains(&want), "{want}: {report}");
    }
    // The definition of `grasp` and its call, in the quickfix list; both renamed in the
    // buffer.
    assert!(lines.contains(&"references\ttrue\t2"), "{report}");
    assert!(lines.contains(&"rename\ttrue\ttrue"), "{report}");
    println!("{report}");
    let _ = std::fs::remove_dir_all(&dir);
}
