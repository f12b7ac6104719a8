// The skill language extension: starts `skillc lsp` and connects VS Code's LSP client to it.
"use strict";

const vscode = require("vscode");
const { LanguageClient, TransportKind } = require("vscode-languageclient/node");

let client;

function activate(context) {
  const config = vscode.workspace.getConfiguration("skillc");
  const [command, ...args] = config.get("server.command", ["skillc", "lsp"]);
  for (const dir of config.get("server.include", [])) {
    args.push("-I", dir);
  }
  const serverOptions = { command, args, transport: TransportKind.stdio };
  const clientOptions = {
    documentSelector: [{ scheme: "file", language: "skill" }],
    synchronize: {
      fileEvents: vscode.workspace.createFileSystemWatcher("**/*.skill"),
    },
  };
  client = new LanguageClient("skillc", "skillc language server", serverOptions, clientOptions);
  context.subscriptions.push(
    vscode.workspace.onDidChangeConfiguration((event) => {
      if (event.affectsConfiguration("skillc.server")) {
        vscode.window.showInformationMessage("Reload the window to restart the skillc language server.");
      }
    }),
  );
  return client.start();
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };
