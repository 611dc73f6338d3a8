task: 1
name: broken
giver: nobody
