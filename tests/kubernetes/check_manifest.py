#!/usr/bin/env python3
"""Checks examples/kubernetes/render-indexed-job.yaml without a cluster (docs/cluster.md).

The structure: an Indexed Job whose completions equal the ConfigMap's SHARDS, pods that render
shard JOB_COMPLETION_INDEX onto a ReadWriteMany volume, a merge Job on the same volume that waits
for every part. Then the containers' own shell scripts are run here, as the pods would run them
(/bin/sh, the ConfigMap's variables, JOB_COMPLETION_INDEX = 0 .. SHARDS-1, the volume's mount
path replaced by a directory), with smaller render settings: the merge's wait must hold while a
part is missing and end once all are there, and the merged image must equal the unsharded render
(relRMSE <= 1e-5).

    check_manifest.py MANIFEST IRAD_BINARY WORK_DIR
"""
import os
import shutil
import subprocess
import sys

import yaml

SMALL = "--width 32 --height 24 --paths 32 --shadow-res 8 --batch 4"


def fail(message):
    print("kubernetes manifest check: FAILED: " + message, file=sys.stderr)
    sys.exit(1)


def expect(condition, message):
    if not condition:
        fail(message)


def script_of(container):
    expect(container.get("command") == ["/bin/sh", "-c"], container["name"] + ": command is not /bin/sh -c")
    args = container.get("args", [])
    expect(len(args) == 1, container["name"] + ": expected one script in args")
    return args[0]


def claim_and_mount(pod, container):
    volumes = {v["name"]: v for v in pod.get("volumes", [])}
    mounts = container.get("volumeMounts", [])
    expect(len(mounts) == 1, container["name"] + ": expected one volume mount")
    volume = volumes.get(mounts[0]["name"])
    expect(volume is not None and "persistentVolumeClaim" in volume, container["name"] + ": mount is not a claim")
    return volume["persistentVolumeClaim"]["claimName"], mounts[0]["mountPath"]


def main():
    manifest, irad, work = sys.argv[1], os.path.realpath(sys.argv[2]), sys.argv[3]
    with open(manifest) as f:
        docs = [d for d in yaml.safe_load_all(f) if d]
    by_kind = {}
    for d in docs:
        by_kind.setdefault(d["kind"], []).append(d)
    claims = by_kind.get("PersistentVolumeClaim", [])
    expect(len(claims) == 1, "expected one PersistentVolumeClaim")
    expect("ReadWriteMany" in claims[0]["spec"]["accessModes"], "the volume must be ReadWriteMany (all pods share it)")
    claim = claims[0]["metadata"]["name"]
    config = by_kind.get("ConfigMap", [])
    expect(len(config) == 1, "expected one ConfigMap")
    env = {k: str(v) for k, v in config[0]["data"].items()}
    for key in ("RENDER_NAME", "SCENE", "SHARDS", "RENDER_ARGS"):
        expect(key in env, "ConfigMap lacks " + key)
    shards = int(env["SHARDS"])

    jobs = {j["metadata"]["name"]: j for j in by_kind.get("Job", [])}
    indexed = [j for j in jobs.values() if j["spec"].get("completionMode") == "Indexed"]
    expect(len(indexed) == 1, "expected one Indexed Job")
    shard_job = indexed[0]["spec"]
    expect(shard_job["completions"] == shards, "completions %s != SHARDS %d" % (shard_job["completions"], shards))
    expect(1 <= shard_job.get("parallelism", 1) <= shards, "parallelism outside 1..SHARDS")
    expect("backoffLimitPerIndex" in shard_job, "a failed shard should be retried alone (backoffLimitPerIndex)")
    pod = shard_job["template"]["spec"]
    expect(pod["restartPolicy"] == "Never", "shard pods: restartPolicy Never (the Job retries the index)")
    shard_container = pod["containers"][0]
    shard_script = script_of(shard_container)
    for needle in ("JOB_COMPLETION_INDEX", "--shard", "irad render"):
        expect(needle in shard_script, "the shard script does not use " + needle)
    shard_claim, shard_mount = claim_and_mount(pod, shard_container)
    expect(shard_claim == claim, "the shards write to another volume than the claim")

    others = [j for j in jobs.values() if j["spec"].get("completionMode") != "Indexed"]
    expect(len(others) == 1, "expected one merge Job")
    merge_pod = others[0]["spec"]["template"]["spec"]
    expect(len(merge_pod.get("initContainers", [])) == 1, "the merge Job should wait for the parts first")
    wait_container, merge_container = merge_pod["initContainers"][0], merge_pod["containers"][0]
    wait_script, merge_script = script_of(wait_container), script_of(merge_container)
    expect("irad merge" in merge_script, "the merge script does not run irad merge")
    for c in (wait_container, merge_container):
        expect(claim_and_mount(merge_pod, c) == (claim, shard_mount), c["name"] + ": not the shards' volume and path")
        expect(c.get("envFrom") == shard_container.get("envFrom"), c["name"] + ": not the shards' ConfigMap")

    # The scripts, run here as the pods run them.
    shutil.rmtree(work, ignore_errors=True)
    volume = os.path.join(os.path.realpath(os.path.dirname(work) or "."), os.path.basename(work), "volume")
    os.makedirs(volume)
    local = lambda script: script.replace(shard_mount, volume)
    run_env = dict(os.environ, **env)
    run_env["RENDER_ARGS"] = SMALL
    run_env["PATH"] = os.path.dirname(irad) + os.pathsep + os.environ.get("PATH", "")
    for k in range(shards):
        r = subprocess.run(["/bin/sh", "-c", local(shard_script)], env=dict(run_env, JOB_COMPLETION_INDEX=str(k)),
                           capture_output=True, text=True)
        expect(r.returncode == 0, "shard %d failed: %s" % (k, r.stderr[-2000:]))
    parts = os.path.join(volume, env["RENDER_NAME"])
    missing = os.path.join(parts, "part_%d.exr" % (shards - 1))
    os.rename(missing, missing + ".away")
    try:
        subprocess.run(["/bin/sh", "-c", local(wait_script)], env=run_env, timeout=3)
        fail("the merge's wait ended although a part was missing")
    except subprocess.TimeoutExpired:
        pass
    os.rename(missing + ".away", missing)
    r = subprocess.run(["/bin/sh", "-c", local(wait_script)], env=run_env, timeout=60)
    expect(r.returncode == 0, "the merge's wait failed")
    r = subprocess.run(["/bin/sh", "-c", local(merge_script)], env=run_env, capture_output=True, text=True)
    expect(r.returncode == 0, "the merge failed: " + r.stderr[-2000:])
    whole = os.path.join(work, "whole.exr")
    r = subprocess.run([irad, "render", env["SCENE"]] + SMALL.split() + ["-o", whole], capture_output=True, text=True)
    expect(r.returncode == 0, "the unsharded render failed: " + r.stderr[-2000:])
    r = subprocess.run([irad, "compare", os.path.join(parts, "merged.exr"), whole], capture_output=True, text=True)
    expect(r.returncode == 0, "compare failed: " + r.stderr)
    rel = float(r.stdout.split("\n")[0].split()[1])
    expect(rel <= 1e-5, "merged vs unsharded relRMSE %g > 1e-5" % rel)
    expect(os.path.exists(os.path.join(parts, "merged.png")), "the merge wrote no preview")
    print("kubernetes manifest check: passed: %d shards, merged vs unsharded relRMSE %g" % (shards, rel))


if __name__ == "__main__":
    main()
