// web/json-locate.js — find where a JSON Pointer (RFC 6901) points inside JSON source text,
// so the page can mark the offending lines of a pasted unit. A small position-recording
// parser; on a syntax error it returns what it has, plus the error offset.

export function indexPointers(src) {
  const map = new Map(); // pointer -> { start, end, keyStart }
  let i = 0;
  const n = src.length;
  const ws = () => { while (i < n && ' \t\r\n'.includes(src[i])) i++; };
  const fail = (msg) => { const e = new Error(msg); e.offset = i; throw e; };
  const esc = (k) => k.replace(/~/g, '~0').replace(/\//g, '~1');

  function str() {
    if (src[i] !== '"') fail('expected string');
    i++;
    let out = '';
    while (i < n && src[i] !== '"') {
      if (src[i] === '\\') {
        const c = src[i + 1];
        if (c === 'u') { out += String.fromCharCode(parseInt(src.substr(i + 2, 4), 16)); i += 6; continue; }
        out += ({ n: '\n', t: '\t', r: '\r', b: '\b', f: '\f' })[c] || c;
        i += 2;
        continue;
      }
      out += src[i++];
    }
    if (i >= n) fail('unterminated string');
    i++;
    return out;
  }

  function value(ptr, keyStart) {
    ws();
    const start = i;
    const c = src[i];
    if (c === '{') {
      i++; ws();
      if (src[i] === '}') { i++; }
      else {
        for (;;) {
          ws();
          const ks = i;
          const k = str();
          ws();
          if (src[i] !== ':') fail('expected :');
          i++;
          value(ptr + '/' + esc(k), ks);
          ws();
          if (src[i] === ',') { i++; continue; }
          if (src[i] === '}') { i++; break; }
          fail('expected , or }');
        }
      }
    } else if (c === '[') {
      i++; ws();
      if (src[i] === ']') { i++; }
      else {
        for (let k = 0; ; k++) {
          value(ptr + '/' + k, undefined);
          ws();
          if (src[i] === ',') { i++; continue; }
          if (src[i] === ']') { i++; break; }
          fail('expected , or ]');
        }
      }
    } else if (c === '"') {
      str();
    } else {
      const m = /^(-?\d+(\.\d+)?([eE][+-]?\d+)?|true|false|null)/.exec(src.slice(i, i + 64));
      if (!m) fail('unexpected character');
      i += m[0].length;
    }
    map.set(ptr, { start, end: i, keyStart: keyStart === undefined ? start : keyStart });
  }

  let errorOffset = -1;
  try {
    value('', undefined);
  } catch (e) {
    errorOffset = typeof e.offset === 'number' ? e.offset : 0;
  }
  return { map, errorOffset };
}

export function lineOf(src, offset) {
  let line = 1;
  for (let k = 0; k < offset && k < src.length; k++) if (src[k] === '\n') line++;
  return line;
}

// Location of pointer in src: the member itself, or (for a missing member) its nearest
// existing parent. Returns { start, end, firstLine, lastLine, exact } or null.
export function locate(index, src, pointer) {
  if (typeof pointer !== 'string') return null;
  let p = pointer;
  let exact = true;
  for (;;) {
    const hit = index.map.get(p);
    if (hit) {
      const start = hit.keyStart;
      // A whole object/array spans many lines; mark only its first line unless exact.
      const end = exact ? hit.end : Math.min(hit.end, src.indexOf('\n', start) < 0 ? hit.end : src.indexOf('\n', start));
      return { start, end, firstLine: lineOf(src, start), lastLine: lineOf(src, Math.max(start, end - 1)), exact };
    }
    if (p === '') return null;
    p = p.slice(0, p.lastIndexOf('/'));
    exact = false;
  }
}
