// Read a DXF file with dxf-parser (an independent parser) and print, per block
// and for model space, each entity's type, layer and vertices as JSON.
// Usage: node read_dxf.mjs FILE.dxf
import DxfParser from 'dxf-parser'
import { readFileSync } from 'node:fs'

const dxf = new DxfParser().parseSync(readFileSync(process.argv[2], 'utf8'))
const simplify = (e) => ({
  type: e.type,
  layer: e.layer,
  closed: Boolean(e.shape || e.closed),
  vertices: (e.vertices || []).map((v) => [v.x, v.y]),
  text: e.text || null,
})
const blocks = {}
for (const [name, b] of Object.entries(dxf.blocks || {})) {
  if (name.startsWith('*')) continue
  blocks[name] = (b.entities || []).map(simplify)
}
console.log(JSON.stringify({ blocks, entities: (dxf.entities || []).map(simplify) }))
