// The page asks for the session token (never put in the URL), opens the
// WebSocket, sends the token first, draws each frame on a canvas and sends
// pointer, wheel and key events as ViewerInput lines (ViewerInput.h).
// window.aura exposes what it saw, for tests and for the curious.
#include "displayserver/ViewerPage.h"

namespace aura {

std::string_view ViewerPage() {
  return R"html(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>Aura viewer</title>
<style>
  body { background: #202020; color: #ddd; font: 14px sans-serif; margin: 1em; }
  canvas { background: #000; display: block; margin-top: 0.5em; touch-action: none; cursor: grab; }
  #status { margin-left: 1em; }
</style>
</head>
<body>
<form id="login">
  <label>Session token <input id="token" type="password" autocomplete="off"></label>
  <button id="connect" type="submit">Connect</button>
  <span id="status">not connected</span>
</form>
<canvas id="view" width="512" height="512" tabindex="0"></canvas>
<script>
"use strict";
const canvas = document.getElementById("view");
const context = canvas.getContext("2d");
const status = document.getElementById("status");
window.aura = { role: "", frame: -1, frames: 0, closed: false };
let socket = null;

function show(text) { status.textContent = text; }

function send(line) {
  if (socket && socket.readyState === WebSocket.OPEN && window.aura.role === "steer") socket.send(line);
}

// Canvas pixels are image pixels: the canvas takes each frame's size.
function position(event) {
  const r = canvas.getBoundingClientRect();
  const x = (event.clientX - r.left) * canvas.width / r.width;
  const y = (event.clientY - r.top) * canvas.height / r.height;
  return x.toFixed(1) + " " + y.toFixed(1);
}
function mods(e) { return (e.shiftKey ? 1 : 0) | (e.ctrlKey ? 2 : 0) | (e.altKey ? 4 : 0); }
const glfwButton = [0, 2, 1];  // DOM: 0 left, 1 middle, 2 right

canvas.addEventListener("contextmenu", (e) => e.preventDefault());
canvas.addEventListener("pointerdown", (e) => {
  canvas.setPointerCapture(e.pointerId);
  canvas.focus();
  send("down " + (glfwButton[e.button] ?? 0) + " " + position(e) + " " + mods(e));
});
canvas.addEventListener("pointermove", (e) => send("move " + position(e)));
canvas.addEventListener("pointerup", (e) => send("up " + (glfwButton[e.button] ?? 0) + " " + position(e) + " " + mods(e)));
canvas.addEventListener("wheel", (e) => {
  e.preventDefault();
  send("wheel " + (e.deltaY < 0 ? 1 : -1));
}, { passive: false });

// GLFW key codes: letters and digits as ASCII, arrows 262..265.
const keys = { ArrowRight: 262, ArrowLeft: 263, ArrowDown: 264, ArrowUp: 265, Equal: 61, Minus: 45 };
function keyCode(e) {
  if (keys[e.code] !== undefined) return keys[e.code];
  if (/^Key[A-Z]$/.test(e.code)) return e.code.charCodeAt(3);
  if (/^Digit[0-9]$/.test(e.code)) return e.code.charCodeAt(5);
  return -1;
}
for (const [type, action] of [["keydown", 1], ["keyup", 0]]) {
  canvas.addEventListener(type, (e) => {
    const code = keyCode(e);
    if (code < 0) return;
    e.preventDefault();
    send("key " + code + " " + (e.repeat ? 2 : action) + " " + mods(e));
  });
}

async function draw(data) {
  const bytes = new DataView(data);
  const frame = Number(bytes.getBigUint64(0, true));
  const type = bytes.getUint8(8) === 0 ? "image/jpeg" : "image/png";
  const bitmap = await createImageBitmap(new Blob([new Uint8Array(data, 9)], { type }));
  if (canvas.width !== bitmap.width || canvas.height !== bitmap.height) {
    canvas.width = bitmap.width;
    canvas.height = bitmap.height;
  }
  context.drawImage(bitmap, 0, 0);
  bitmap.close();
  window.aura.frame = frame;
  window.aura.frames += 1;
  show((window.aura.role === "steer" ? "steering" : "watching") + ", frame " + frame);
}

document.getElementById("login").addEventListener("submit", (e) => {
  e.preventDefault();
  if (socket) socket.close();
  socket = new WebSocket("ws://" + location.host + "/ws");
  socket.binaryType = "arraybuffer";
  socket.onopen = () => { socket.send(document.getElementById("token").value); show("connected"); };
  socket.onmessage = (m) => {
    if (typeof m.data === "string") { window.aura.role = m.data; show(m.data === "steer" ? "steering" : "watching"); }
    else draw(m.data);
  };
  socket.onclose = () => { window.aura.closed = true; show("closed"); };
});
</script>
</body>
</html>
)html";
}

}  // namespace aura
