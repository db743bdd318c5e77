// Checks the manifest and the package: every file the manifest names exists, the `pddl`
// language is left to PDDL extensions (its grammar is contributed for embedding only), and
// `vsce ls` (what `npm run package` puts in the .vsix) lists the bundle and not the sources.
// Paths are relative to this file, so the test runs from any checkout location.
'use strict';

const test = require('node:test');
const assert = require('node:assert');
const fs = require('node:fs');
const path = require('node:path');
const { execFileSync } = require('node:child_process');

const here = path.join(__dirname, '..');
const manifest = JSON.parse(fs.readFileSync(path.join(here, 'package.json'), 'utf8'));

test('the manifest names files that exist, a license and a repository', () => {
  assert.ok(manifest.repository && manifest.repository.url, 'a repository field');
  assert.ok(fs.existsSync(path.join(here, 'LICENSE')));
  assert.ok(fs.existsSync(path.join(here, manifest.main)), `${manifest.main}: run \`npm run bundle\``);
  for (const l of manifest.contributes.languages) {
    assert.ok(fs.existsSync(path.join(here, l.configuration)), l.configuration);
  }
  for (const g of manifest.contributes.grammars) {
    assert.ok(fs.existsSync(path.join(here, g.path)), g.path);
  }
});

test('only ctask is registered as a language; PDDL is a grammar for embedding', () => {
  const ids = manifest.contributes.languages.map((l) => l.id);
  assert.deepStrictEqual(ids, ['ctask']);
  const pddl = manifest.contributes.grammars.find((g) => g.path.endsWith('pddl.tmLanguage.json'));
  assert.strictEqual(pddl.language, undefined);
  // Its scope is the extension's own, so that it never replaces another extension's.
  assert.notStrictEqual(pddl.scopeName, 'source.pddl');
  const ctask = manifest.contributes.grammars.find((g) => g.language === 'ctask');
  const grammar = fs.readFileSync(path.join(here, ctask.path), 'utf8');
  assert.ok(grammar.includes(`"include": "${pddl.scopeName}"`));
});

test('the bundle is one file that needs nothing but vscode', () => {
  const bundle = fs.readFileSync(path.join(here, manifest.main), 'utf8');
  const required = [...bundle.matchAll(/require\(["']([^"']+)["']\)/g)].map((m) => m[1]);
  const outside = required.filter((r) => r !== 'vscode' && !r.startsWith('node:') && !isBuiltin(r));
  assert.deepStrictEqual(outside, []);
});

function isBuiltin(name) {
  return require('node:module').builtinModules.includes(name);
}

test('the package holds the bundle, the grammars and the license, and no sources', () => {
  const vsce = require.resolve('@vscode/vsce/vsce');
  const out = execFileSync(process.execPath, [vsce, 'ls', '--no-dependencies'], { cwd: here, encoding: 'utf8' });
  const files = out.split('\n').map((l) => l.trim()).filter(Boolean);
  for (const want of ['dist/extension.js', 'syntaxes/ctask.tmLanguage.json', 'syntaxes/pddl.tmLanguage.json', 'LICENSE', 'package.json']) {
    assert.ok(files.includes(want), `${want} missing from ${files.join(', ')}`);
  }
  for (const f of files) {
    assert.ok(!f.startsWith('src/') && !f.startsWith('test/') && !f.startsWith('node_modules/'), f);
  }
});
