// Decodes a replay's frames (the inverse of maintbot/report/replay.cpp; docs/replay.md): base64
// of LEB128 varints, each a zigzag-coded change of one channel from the frame before, where a 0
// is followed by the length of its run of zeros less one. Channels per frame: the time, then
// x y z qw qx qy qz of each moving body.
function varints(bytes) {
  const out = [];
  let i = 0;
  const next = () => {
    let v = 0;
    let scale = 1;
    for (;;) {
      const b = bytes[i++];
      v += (b & 0x7f) * scale;
      if ((b & 0x80) === 0) return v;
      scale *= 128;
    }
  };
  while (i < bytes.length) {
    const u = next();
    if (u === 0) {
      const run = next() + 1;
      for (let k = 0; k < run; ++k) out.push(0);
    } else {
      out.push(u % 2 === 0 ? u / 2 : -(u + 1) / 2);
    }
  }
  return out;
}

export function decodeFrames(frames) {
  const binary = atob(frames.data);
  const bytes = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; ++i) bytes[i] = binary.charCodeAt(i);
  const values = varints(bytes);
  const moving = frames.moving;
  const channels = 1 + 7 * moving.length;
  const q = frames.quantum;
  const sum = new Float64Array(channels);
  const t = [];
  const poses = [];
  for (let f = 0; f < frames.count; ++f) {
    const pose = new Float64Array(7 * moving.length);
    for (let c = 0; c < channels; ++c) {
      sum[c] += values[f * channels + c] || 0;
      if (c === 0) {
        t.push(sum[c] * q.t);
      } else {
        pose[c - 1] = sum[c] * ((c - 1) % 7 < 3 ? q.position : q.quaternion);
      }
    }
    poses.push(pose);
  }
  return { t, moving, poses };
}
