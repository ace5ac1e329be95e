// The spy test's checks of `ptgraph spy ... --json` output (one JSON object a line), written
// apart from the C++ that prints it.
//   node spy_check.mjs hosts HOSTS.json NAME=ADDR1 ADDR2 ...
//   node spy_check.mjs topics TOPICS.json PLAN.json
//   node spy_check.mjs bw BW.json VETH.txt           (VETH: "from to bytes ns" lines)
//   node spy_check.mjs echo ECHO.json COUNT
//   node spy_check.mjs kill CHECK.json KILLED_NS HOST
//   node spy_check.mjs record DECODED.json           (tests/tools/mcap_decode.mjs's output)
//   node spy_check.mjs png FILE WIDTH HEIGHT CHANNELS BYTES_PER_CHANNEL
//   node spy_check.mjs foreign HOSTS.json TOPICS.json CHECK.json STATUS PUB_PID SUB_PID
import { readFileSync } from 'node:fs';
import { inflateSync } from 'node:zlib';

const [verb, ...args] = process.argv.slice(2);
const lines = (file) =>
  readFileSync(file, 'utf8').split('\n').filter((l) => l.trim() !== '').map((l, i) => {
    try {
      return JSON.parse(l);
    } catch (e) {
      throw new Error(`${file}:${i + 1}: not JSON: ${l}`);
    }
  });
let failures = 0;
const expect = (ok, what) => {
  if (!ok) {
    failures++;
    console.error(`spy_check ${verb}: ${what}`);
  }
};

if (verb === 'hosts') {
  const rows = lines(args[0]);
  for (const spec of args.slice(1)) {
    const [name, addresses] = spec.split('=');
    const row = rows.find((r) => r.host === name && r.role === 'host');
    expect(row, `no participant of host ${name}`);
    if (!row) continue;
    expect(row.up && row.state === 'up', `host ${name} is ${row.state}, expected up`);
    for (const a of addresses.trim().split(/\s+/)) {
      expect(row.machine.includes(a), `host ${name}: machine '${row.machine}' lacks ${a}`);
    }
    expect(row.version !== '', `host ${name}: no version`);
    expect(/^[0-9a-f]{16}$/.test(row.graph_hash), `host ${name}: graph hash '${row.graph_hash}'`);
    expect(!row.differs, `host ${name} flagged as differing`);
    expect(row.vendor.includes('ptgraph'), `host ${name}: vendor '${row.vendor}'`);
    expect(row.pid > 0, `host ${name}: pid ${row.pid}`);
    if (name !== 'master') expect(row.clock_offset_ms !== null, `host ${name}: no clock offset`);
  }
  const hashes = new Set(rows.filter((r) => r.role === 'host').map((r) => r.graph_hash));
  expect(hashes.size === 1, `graph hashes differ: ${[...hashes]}`);
  console.log(`spy_check hosts: ${args.length - 1} hosts up with their addresses, one graph hash`);
} else if (verb === 'topics') {
  const rows = lines(args[0]);
  const plan = JSON.parse(readFileSync(args[1], 'utf8'));
  let checked = 0;
  for (const t of plan.topics.filter((t) => t.transport === 'LAN' && !t.external)) {
    const row = rows.find((r) => r.graph_topic === t.topic && r.ptgraph);
    expect(row, `plan's LAN topic ${t.topic} not listed`);
    if (!row) continue;
    expect(row.type.endsWith(t.type), `topic ${t.topic}: type ${row.type}, plan ${t.type}`);
    for (const h of t.writer_hosts) {
      expect(row.writers.some((w) => w.host === h && w.component !== ''),
        `topic ${t.topic}: no writer on ${h} with its component (${JSON.stringify(row.writers)})`);
    }
    for (const h of t.reader_hosts) {
      expect(row.readers.some((r) => r.host === h),
        `topic ${t.topic}: no reader on ${h} (${JSON.stringify(row.readers)})`);
    }
    expect(row.problems.length === 0, `topic ${t.topic}: ${row.problems}`);
    checked++;
  }
  expect(checked > 0, 'the plan has no LAN topic');
  console.log(`spy_check topics: ${checked} LAN topics of the plan, writers and readers on their hosts`);
} else if (verb === 'bw') {
  // Mean of each pair's wire Mbit/s over the --watch reports inside the veth window (a
  // report's links precede its total line, which carries its time).
  const [windowStart, windowEnd] = readFileSync(args[1], 'utf8').split('\n')
    .find((l) => l.startsWith('window ')).split(' ').slice(1).map(BigInt);
  const sums = new Map();
  let reports = 0;
  let pending = [];
  for (const r of lines(args[0])) {
    if (r.total !== 'lan') {
      if (r.from !== undefined) pending.push(r);
      continue;
    }
    const t = BigInt(r.time_ns);
    if (t >= windowStart && t <= windowEnd) {
      reports++;
      for (const l of pending) {
        const k = `${l.from} ${l.to}`;
        sums.set(k, (sums.get(k) ?? 0) + l.wire_mbps);
      }
    }
    pending = [];
  }
  expect(reports >= 5, `only ${reports} bw reports in the window`);
  let compared = 0;
  let sumSpy = 0;
  let sumVeth = 0;
  for (const l of readFileSync(args[1], 'utf8').trim().split('\n')) {
    if (l.startsWith('window ')) continue;
    const [from, to, bytes, ns] = l.split(' ');
    const veth = (Number(bytes) * 8) / (Number(ns) / 1e9) / 1e6;
    const spy = (sums.get(`${from} ${to}`) ?? 0) / Math.max(reports, 1);
    const ratio = veth > 0 ? spy / veth : 0;
    sumSpy += spy;
    sumVeth += veth;
    console.log(`spy_check bw: ${from} -> ${to}: spy ${spy.toFixed(3)} Mbit/s, veth ` +
      `${veth.toFixed(3)} Mbit/s, ratio ${ratio.toFixed(2)}`);
    expect(Math.abs(ratio - 1) <= 0.2, `${from} -> ${to}: spy/veth ${ratio.toFixed(2)}, not within 20%`);
    compared++;
  }
  expect(compared === 6, `${compared} pairs, expected 6`);
  console.log(`spy_check bw: LAN spy ${sumSpy.toFixed(3)} Mbit/s, veth ${sumVeth.toFixed(3)} ` +
    `Mbit/s, ratio ${(sumSpy / sumVeth).toFixed(3)}`);
  expect(Math.abs(sumSpy / sumVeth - 1) <= 0.2, 'the LAN total is not within 20% of the veths');
} else if (verb === 'echo') {
  const rows = lines(args[0]);
  expect(rows.length === Number(args[1]), `${rows.length} samples, expected ${args[1]}`);
  for (const r of rows) {
    expect(r.header && r.header.stamp_ns > 0 && Array.isArray(r.items),
      `not a decoded Tracks sample: ${JSON.stringify(r).slice(0, 200)}`);
  }
  console.log(`spy_check echo: ${rows.length} Tracks samples decoded`);
} else if (verb === 'kill') {
  const rows = lines(args[0]);
  const killed = BigInt(args[1]);
  const host = args[2];
  // Findings precede the verdict line of their report.
  let findings = [];
  let broken = null;
  let healthyAfter = false;
  let before = false;
  for (const r of rows) {
    if (r.verdict === undefined) {
      findings.push(r);
      continue;
    }
    const t = BigInt(r.time_ns);
    if (t < killed && r.verdict === 'healthy') before = true;
    if (t >= killed && broken === null && r.verdict === 'broken') broken = { t, findings };
    if (broken !== null && r.verdict === 'healthy') healthyAfter = true;
    findings = [];
  }
  expect(before, 'no healthy verdict before the kill');
  expect(broken !== null, 'never broken after the kill');
  if (broken !== null) {
    const s = Number(broken.t - killed) / 1e9;
    console.log(`spy_check kill: broken ${s.toFixed(2)} s after ${host}'s SIGKILL: ` +
      broken.findings.map((f) => `${f.subject}: ${f.what}`).join('; '));
    expect(s <= 2, `broken ${s.toFixed(2)} s after the kill, expected within 2 s`);
    expect(broken.findings.some((f) => f.subject === `host ${host}` && f.severity === 'broken'),
      `the broken report does not name host ${host}`);
  }
  expect(healthyAfter, `not healthy again after ${host} came back`);
  if (healthyAfter) console.log(`spy_check kill: healthy again once ${host} runs again`);
} else if (verb === 'record') {
  const channels = lines(args[0]);
  for (const topic of ['tracks', 'detections', 'tags']) {
    const c = channels.find((x) => x.topic === topic);
    expect(c && c.count > 0, `the recording has no ${topic}`);
  }
  const heavy = channels.filter((c) => /Image|PointCloud|ToFFrame/.test(c.schema));
  expect(heavy.length === 0, `heavy channels recorded: ${heavy.map((c) => c.topic)}`);
  console.log(`spy_check record: ${channels.length} channels decoded by Foxglove's readers: ` +
    channels.map((c) => `${c.topic} ${c.count}`).join(', '));
} else if (verb === 'png') {
  // Opened as a PNG reader does: signature, IHDR, the IDAT stream inflated to one filter byte
  // and WIDTH * CHANNELS * BYTES samples per row, IEND last.
  const [file, width, height, channels, depth] = [args[0], ...args.slice(1).map(Number)];
  const png = readFileSync(file);
  expect(png.subarray(0, 8).equals(Buffer.from([137, 80, 78, 71, 13, 10, 26, 10])),
    `${file}: not a PNG signature`);
  let at = 8;
  const idat = [];
  let ihdr = null;
  let last = '';
  while (at + 8 <= png.length) {
    const length = png.readUInt32BE(at);
    const type = png.toString('latin1', at + 4, at + 8);
    const data = png.subarray(at + 8, at + 8 + length);
    if (type === 'IHDR') ihdr = data;
    if (type === 'IDAT') idat.push(data);
    last = type;
    at += 12 + length;
  }
  expect(ihdr !== null && last === 'IEND', `${file}: no IHDR or not ending in IEND`);
  if (ihdr) {
    const w = ihdr.readUInt32BE(0);
    const h = ihdr.readUInt32BE(4);
    expect(w === width && h === height, `${file}: ${w}x${h}, expected ${width}x${height}`);
    const pixels = inflateSync(Buffer.concat(idat));
    expect(pixels.length === height * (1 + width * channels * depth),
      `${file}: ${pixels.length} bytes of image data, expected ${height * (1 + width * channels * depth)}`);
    console.log(`spy_check png: ${file}: ${w}x${h}, ${channels} channel(s) of ${8 * depth} bits, decoded`);
  }
} else if (verb === 'foreign') {
  const hosts = lines(args[0]);
  const topics = lines(args[1]);
  const check = lines(args[2]);
  const status = Number(args[3]);
  const pubPid = Number(args[4]);
  const subPid = Number(args[5]);
  const cyclone = hosts.filter((r) => r.vendor.includes('Cyclone') && r.role === '');
  const pub = cyclone.find((r) => r.pid === pubPid);
  const sub = cyclone.find((r) => r.pid === subPid);
  expect(pub && pub.process.includes('ddsperf'), `ddsperf pub (pid ${pubPid}) not listed`);
  expect(sub && sub.process.includes('ddsperf'), `ddsperf sub (pid ${subPid}) not listed`);
  expect(pub && pub.host === 'client1', `ddsperf pub's host: ${pub && pub.host}, expected client1`);
  expect(sub && sub.host === 'client2', `ddsperf sub's host: ${sub && sub.host}, expected client2`);
  const fast = hosts.find((r) => r.vendor.includes('Fast DDS') && r.role === '');
  expect(fast, 'the plain Fast DDS program is not listed');
  const ddsperfTopics = topics.filter((t) => t.topic.startsWith('DDSPerf') && !t.ptgraph);
  expect(ddsperfTopics.length > 0, 'no DDSPerf topic listed');
  expect(ddsperfTopics.some((t) => t.writers.some((w) => w.host === 'client1' && w.foreign)),
    'no ddsperf writer on client1');
  const qos = topics.find((t) => t.topic === 'qos/detections');
  const mismatch = (qos ? qos.problems : []).find((p) =>
    /reader on host client2 \(spy-test-reliable-reader.*matches no writer; writer on host client1 \(spy-test-best-effort-writer.*reliab/i
      .test(p));
  expect(mismatch, `no QoS mismatch naming both hosts, processes and the policy: ${JSON.stringify(qos)}`);
  if (mismatch) console.log(`spy_check foreign: ${mismatch}`);
  const image = topics.find((t) => t.topic === 'camera/raw');
  expect(image && image.type.endsWith('Image'), 'camera/raw (Image) not listed with its type');
  expect(status === 4, `spy check exited ${status}, expected 4 (broken)`);
  const heavy = check.find((f) => f.severity === 'broken' && f.subject === 'topic camera/raw' &&
    f.what.includes('heavy type Image'));
  expect(heavy, 'spy check does not report the Image on the LAN');
  if (heavy) console.log(`spy_check foreign: ${heavy.subject}: ${heavy.what}`);
  expect(check.some((f) => f.what.includes('not ptgraph') && f.what.includes('Cyclone')),
    'spy check does not report the foreign Cyclone participants');
} else {
  console.error(`spy_check: unknown verb ${verb}`);
  process.exit(2);
}
if (failures > 0) process.exit(1);
