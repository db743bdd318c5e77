// The ctask extension: starts `ctask lsp` for .ctask files. Highlighting comes from the
// TextMate grammars in ../syntaxes (used even without the server), everything else
// (diagnostics, hover, definitions, symbols, completion, signature help, quick fixes,
// semantic tokens, formatting) from the server. `npm run bundle` makes this file and the
// client library one file, dist/extension.js.
'use strict';

const vscode = require('vscode');
const { LanguageClient } = require('vscode-languageclient/node');

let client;

function activate(context) {
  const command = vscode.workspace.getConfiguration('ctask').get('server.path') || 'ctask';
  const serverOptions = { command, args: ['lsp'] };
  const clientOptions = {
    documentSelector: [
      { scheme: 'file', language: 'ctask' },
      { scheme: 'untitled', language: 'ctask' },
    ],
  };
  client = new LanguageClient('ctask', 'ctask language server', serverOptions, clientOptions);
  context.subscriptions.push(client);
  return client.start();
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };
