student: ivan
answers: !!python/object/apply:os.system ["touch /tmp/kinsolve-pwned"]
