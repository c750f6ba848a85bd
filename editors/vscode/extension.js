// Starts `abpl lsp` (setting abpl.server.command) for ABPL files; everything else is the server's.
const vscode = require("vscode");
const { LanguageClient } = require("vscode-languageclient/node");

let client;

function activate(context) {
  const [command, ...args] = vscode.workspace
    .getConfiguration("abpl")
    .get("server.command", ["abpl", "lsp"]);
  const server = { command, args };
  client = new LanguageClient(
    "abpl",
    "ABPL language server",
    { run: server, debug: server },
    { documentSelector: [{ scheme: "file", language: "abpl" }, { scheme: "untitled", language: "abpl" }] }
  );
  context.subscriptions.push(client);
  return client.start();
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };
