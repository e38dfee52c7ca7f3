// Validates every manifest under deploy/ offline against the Kubernetes OpenAPI schemas of the
// npm package kubernetes-models (no API server needed). Usage: scripts/deploy/validate-manifests.sh
import fs from "node:fs";
import path from "node:path";
import * as yaml from "js-yaml";
import { Service, PersistentVolumeClaim, ConfigMap, Secret } from "kubernetes-models/v1";
import { Deployment, StatefulSet } from "kubernetes-models/apps/v1";
import { Job } from "kubernetes-models/batch/v1";
import { HorizontalPodAutoscaler } from "kubernetes-models/autoscaling/v2";
import { PodDisruptionBudget } from "kubernetes-models/policy/v1";

const kinds = { Service, PersistentVolumeClaim, ConfigMap, Secret, Deployment, StatefulSet, Job,
                HorizontalPodAutoscaler, PodDisruptionBudget };
const dir = process.argv[2];
let failures = 0, checked = 0;
for (const file of fs.readdirSync(dir).filter((f) => /\.ya?ml$/.test(f)).sort()) {
  const docs = yaml.loadAll(fs.readFileSync(path.join(dir, file), "utf8")).filter(Boolean);
  for (const doc of docs) {
    const Kind = kinds[doc.kind];
    const name = `${file}: ${doc.kind}/${doc.metadata?.name}`;
    if (!Kind) { console.error(`${name}: kind not known to this validator`); failures++; continue; }
    try { new Kind(doc).validate(); checked++; console.log(`ok   ${name}`); }
    catch (e) { failures++; console.error(`FAIL ${name}: ${e.message}`); }
  }
}
console.log(`${checked} manifests valid, ${failures} failed`);
process.exit(failures ? 1 : 0);
