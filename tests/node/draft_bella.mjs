// Draft the Bella bodice block (back and front with side dart) from a
// FreeSewing measurement set written by `scanblock measure --freesewing`.
// Usage: node draft_bella.mjs SET.json OUT.svg  -> prints the drafted points as JSON.
import { Design } from '@freesewing/core'
import { back, frontSideDart } from '@freesewing/bella'
import { readFileSync, writeFileSync } from 'node:fs'

const set = JSON.parse(readFileSync(process.argv[2], 'utf8'))
const Block = new Design({ data: { name: 'bella-block', version: '0' }, parts: [back, frontSideDart] })
const pattern = new Block({ measurements: set.measurements })
pattern.draft()
const svg = pattern.render()
if (process.argv[3]) writeFileSync(process.argv[3], svg)
const parts = {}
for (const [name, part] of Object.entries(pattern.parts[0])) {
  const points = {}
  for (const [k, p] of Object.entries(part.points)) if (!k.startsWith('__')) points[k] = [p.x, p.y]
  const paths = {}
  for (const [k, p] of Object.entries(part.paths)) if (!k.startsWith('__')) paths[k] = p.length()
  parts[name] = { points, paths }
}
console.log(JSON.stringify({
  parts,
  options: pattern.settings[0].options,
  errors: pattern.store.logs.error,
  svgBytes: svg.length,
}))
