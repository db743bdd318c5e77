// Tokenizes every examples/*.ctask file with the extension's TextMate grammars, through
// vscode-textmate and vscode-oniguruma (the engine VS Code itself uses), and checks the
// scopes of keywords, names and embedded PDDL.
'use strict';

const test = require('node:test');
const assert = require('node:assert');
const fs = require('node:fs');
const path = require('node:path');
const vsctm = require('vscode-textmate');
const oniguruma = require('vscode-oniguruma');

const here = path.join(__dirname, '..');
const examples = path.join(here, '..', '..', 'examples');

const grammarFiles = {
  'source.ctask': path.join(here, 'syntaxes', 'ctask.tmLanguage.json'),
  'source.ctask.pddl': path.join(here, 'syntaxes', 'pddl.tmLanguage.json'),
};

async function registry() {
  const wasm = fs.readFileSync(require.resolve('vscode-oniguruma/release/onig.wasm'));
  await oniguruma.loadWASM(wasm.buffer.slice(wasm.byteOffset, wasm.byteOffset + wasm.byteLength));
  return new vsctm.Registry({
    onigLib: Promise.resolve({
      createOnigScanner: (sources) => new oniguruma.OnigScanner(sources),
      createOnigString: (s) => new oniguruma.OnigString(s),
    }),
    loadGrammar: async (scopeName) => {
      const file = grammarFiles[scopeName];
      if (!file) return null;
      return vsctm.parseRawGrammar(fs.readFileSync(file, 'utf8'), file);
    },
  });
}

/// Every token of a text: its line, its text and its scopes.
function tokenize(grammar, text) {
  const out = [];
  let stack = vsctm.INITIAL;
  text.split('\n').forEach((line, n) => {
    const r = grammar.tokenizeLine(line, stack);
    for (const t of r.tokens) {
      out.push({ line: n, text: line.slice(t.startIndex, t.endIndex), scopes: t.scopes });
    }
    stack = r.ruleStack;
  });
  return { tokens: out, end: stack };
}

function find(tokens, text, nth = 0) {
  const all = tokens.filter((t) => t.text === text);
  assert.ok(all.length > nth, `token ${JSON.stringify(text)} #${nth} not found`);
  return all[nth];
}

function hasScope(tok, scope) {
  return tok.scopes.some((s) => s === scope || s.startsWith(scope + '.'));
}

function assertScope(tok, scope) {
  assert.ok(hasScope(tok, scope), `${JSON.stringify(tok.text)} (line ${tok.line}) has ${tok.scopes.join(' ')}, not ${scope}`);
}

let grammarPromise;
function ctaskGrammar() {
  grammarPromise ??= registry().then((r) => r.loadGrammar('source.ctask'));
  return grammarPromise;
}

const files = fs.readdirSync(examples).filter((f) => f.endsWith('.ctask')).sort();

test('there are examples to tokenize', () => {
  assert.ok(files.length >= 4, files.join(', '));
});

for (const f of files) {
  test(`${f}: keywords, names, comments and PDDL get their scopes`, async () => {
    const grammar = await ctaskGrammar();
    const text = fs.readFileSync(path.join(examples, f), 'utf8');
    const { tokens } = tokenize(grammar, text);
    const lines = text.split('\n');

    // Item keywords at the start of a line are declarations, and the names after them
    // are names of their kind.
    lines.forEach((l, n) => {
      const m = /^(robot|world|domain|action|task|predicate|bind)\s+([A-Za-z_][A-Za-z0-9_-]*)/.exec(l);
      if (!m) return;
      const kw = tokens.find((t) => t.line === n && t.text === m[1]);
      assertScope(kw, 'keyword.declaration.ctask');
      const name = tokens.find((t) => t.line === n && t.text === m[2]);
      const want = { robot: 'entity.name.type', world: 'entity.name.type', domain: 'entity.name.type', bind: 'entity.name.namespace' }[m[1]] ?? 'entity.name.function';
      assertScope(name, want);
    });

    // Comments are comments, and nothing inside them is a keyword.
    for (const t of tokens) {
      if (t.text.trim().startsWith('//')) assertScope(t, 'comment.line.double-slash.ctask');
      if (hasScope(t, 'comment')) {
        assert.ok(!t.scopes.some((s) => s.startsWith('keyword')), `keyword inside a comment: ${t.text}`);
      }
    }

    // PDDL scopes appear only inside `pddl { … }` blocks and plan goals.
    const pddlLines = new Set();
    let inBlock = false;
    lines.forEach((l, n) => {
      if (/pddl\s*\{/.test(l)) inBlock = true;
      if (inBlock || /\bplan\s+\S+\s+goal\s*\(/.test(l)) pddlLines.add(n);
      if (inBlock && /^\s*\}\s*$/.test(l)) inBlock = false;
    });
    for (const t of tokens) {
      if (hasScope(t, 'source.pddl')) {
        assert.ok(pddlLines.has(t.line), `PDDL scope outside PDDL on line ${t.line}: ${t.text}`);
      }
    }

    // Numbers are numbers, including those with units.
    for (const t of tokens) {
      if (/^-?[0-9]+(\.[0-9]+)?$/.test(t.text) && !hasScope(t, 'comment')) {
        assert.ok(hasScope(t, 'constant.numeric'), `${t.text} on line ${t.line}: ${t.scopes.join(' ')}`);
      }
    }
  });
}

test('blocks_rearrange.ctask: the embedded PDDL domain and the plan goal', async () => {
  const grammar = await ctaskGrammar();
  const text = fs.readFileSync(path.join(examples, 'blocks_rearrange.ctask'), 'utf8');
  const { tokens, end } = tokenize(grammar, text);

  const action = find(tokens, ':action');
  assertScope(action, 'meta.embedded.block.pddl');
  assertScope(action, 'keyword.other.section.pddl');
  assertScope(find(tokens, '?b'), 'variable.parameter.pddl');
  assertScope(find(tokens, 'graspable', 0), 'entity.name.function.pddl');
  assertScope(find(tokens, 'forall'), 'keyword.operator.logical.pddl');
  assertScope(find(tokens, 'define'), 'keyword.control.define.pddl');
  const block = tokens.find((t) => t.text === 'block' && hasScope(t, 'source.pddl') && hasScope(t, 'entity.name.type.pddl'));
  assert.ok(block, 'a `- block` type in the domain');

  // The binding after the block is .ctask again.
  const bind = tokens.find((t) => t.text === 'bind');
  assert.ok(!hasScope(bind, 'source.pddl'));
  assertScope(bind, 'keyword.declaration.ctask');

  // `plan blocks goal (and (on A T) …)`: the goal is PDDL, the domain a namespace.
  const plan = find(tokens, 'plan');
  assertScope(plan, 'keyword.control.plan.ctask');
  const domain = tokens.find((t) => t.line === plan.line && t.text === 'blocks');
  assertScope(domain, 'entity.name.namespace.ctask');
  const on = tokens.find((t) => t.line === plan.line && t.text === 'on');
  assertScope(on, 'meta.embedded.goal.pddl');
  assertScope(on, 'entity.name.function.pddl');
  // The line after the goal is .ctask again.
  const move = tokens.find((t) => t.line === plan.line + 1 && t.text === 'move');
  assert.ok(!hasScope(move, 'source.pddl'));
  assertScope(move, 'keyword.other.ctask');

  // The grammar ends the file where it started: every block was closed.
  assert.strictEqual(end.depth, 1);
});

test('pick_place.ctask: robot parts, entities, calls, strings and units', async () => {
  const grammar = await ctaskGrammar();
  const text = fs.readFileSync(path.join(examples, 'pick_place.ctask'), 'utf8');
  const { tokens } = tokenize(grammar, text);
  assertScope(find(tokens, 'joint'), 'keyword.other.robot.ctask');
  assertScope(find(tokens, 'shoulder_pan'), 'variable.other.member.ctask');
  assertScope(find(tokens, 'glass'), 'variable.other.constant.ctask');
  assertScope(find(tokens, 'sequence'), 'keyword.control.ctask');
  assertScope(find(tokens, 'capsule'), 'support.type.shape.ctask');
  assertScope(find(tokens, 'drive_near', 1), 'entity.name.function.call.ctask');
  assertScope(find(tokens, 'deg'), 'keyword.other.unit.ctask');
  assertScope(find(tokens, '..'), 'keyword.operator.ctask');
});

test('three_glasses_bin.ctask: URDF string and automaton states', async () => {
  const grammar = await ctaskGrammar();
  const text = fs.readFileSync(path.join(examples, 'three_glasses_bin.ctask'), 'utf8');
  const { tokens } = tokenize(grammar, text);
  const s = tokens.find((t) => t.text.includes('robots/mm7.urdf'));
  assertScope(s, 'string.quoted.double.ctask');
  assertScope(find(tokens, 'fill', 0), 'entity.name.label.ctask');
  assertScope(find(tokens, 'automaton'), 'keyword.control.ctask');
});
